// Parameters that default to another module's value (ParamSpec fallback): resolution in role
// order, an absent role, a given value that differs (accepted, named warning or error), and the
// mistakes in a spec's fallback that are errors whatever the run file says.
#include <catch2/catch.hpp>

#include <string>

#include "cloudfall_core/config.hpp"

using namespace cloudfall;
using namespace cloudfall::core;

namespace {

ParamSpec hydro_spec() {
  ParamSpec s("sph", "test hydro");
  s.optional<long long>("neighbours", 50, "target neighbours").min(1);
  return s;
}

// A diagnostics module whose `neighbours` defaults to the hydro's; `fallback` and the policy vary.
ParamSpec monitor_spec(const std::string& fallback = "hydro.neighbours",
                       FallbackMismatch policy = FallbackMismatch::warn) {
  ParamSpec s("jeans_monitor", "test monitor");
  s.optional<double>("neighbours", 50.0, "neighbours per smoothing sphere").fallback(fallback, policy).min_exclusive(0.0);
  return s;
}

ParamSpec eos_spec() {
  ParamSpec s("isothermal", "test eos");
  s.optional<double>("mu", 2.33, "mean molecular weight");
  return s;
}

RunConfig resolve_with(const std::string& yaml, const ParamSpec& monitor) {
  return ConfigDocument::from_string(yaml, "cloud.yaml").resolve([&](const std::string& r, const std::string& name, const SourceLocation& w) {
    if (r == "hydro" && name == "sph") return hydro_spec();
    if (r == "eos" && name == "isothermal") return eos_spec();
    if (r == "diagnostics" && name == "jeans_monitor") return monitor;
    throw ConfigError(w.str() + ": unknown plugin '" + name + "'");
  });
}

std::string error_with(const std::string& yaml, const ParamSpec& monitor) {
  try {
    resolve_with(yaml, monitor);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const ModuleSelection& diagnostics(const RunConfig& c) {
  const ModuleSelection* m = c.find("diagnostics");
  REQUIRE(m);
  return *m;
}

}  // namespace

TEST_CASE("fallback: jeans_monitor.neighbours gets hydro.neighbours (an earlier role)", "[config][fallback]") {
  const RunConfig c = resolve_with("hydro: {plugin: sph, neighbours: 64}\ndiagnostics: [{plugin: jeans_monitor}]\n",
                                   monitor_spec());
  const Params& p = diagnostics(c).params;
  CHECK(p.get<double>("neighbours") == 64.0);  // the hydro's integer, as this parameter's real
  CHECK_FALSE(p.given("neighbours"));
  CHECK(p.location("neighbours").line == 1);  // points at where the value was written: hydro's line
  CHECK(c.warnings.empty());
  CHECK(c.resolved_yaml.find("neighbours: 64") != std::string::npos);
  // the hydro's own default counts as its value too
  const RunConfig d = resolve_with("hydro: {plugin: sph}\ndiagnostics: {plugin: jeans_monitor}\n", monitor_spec());
  CHECK(diagnostics(d).params.get<double>("neighbours") == 50.0);
}

TEST_CASE("fallback: with no hydro section (or hydro: none) the parameter's own default applies", "[config][fallback]") {
  ParamSpec m("jeans_monitor", "test monitor");
  m.optional<double>("neighbours", 32.0, "neighbours").fallback("hydro.neighbours", FallbackMismatch::warn);
  CHECK(diagnostics(resolve_with("diagnostics: {plugin: jeans_monitor}\n", m)).params.get<double>("neighbours") == 32.0);
  CHECK(diagnostics(resolve_with("hydro: {plugin: none}\ndiagnostics: {plugin: jeans_monitor}\n", m))
            .params.get<double>("neighbours") == 32.0);
}

TEST_CASE("fallback: a given value equal to the fallback's is silent; a different one warns by name", "[config][fallback]") {
  const RunConfig same = resolve_with(
      "hydro: {plugin: sph, neighbours: 50}\ndiagnostics: [{plugin: jeans_monitor, neighbours: 50}]\n", monitor_spec());
  CHECK(same.warnings.empty());
  const RunConfig differ = resolve_with(
      "hydro: {plugin: sph, neighbours: 50}\ndiagnostics: [{plugin: jeans_monitor, neighbours: 64}]\n", monitor_spec());
  CHECK(diagnostics(differ).params.get<double>("neighbours") == 64.0);  // the run goes on with the given value
  REQUIRE(differ.warnings.size() == 1);
  CHECK(differ.warnings[0] ==
        "[fallback-mismatch] cloud.yaml:2:51: diagnostics.0.neighbours: 64.0 differs from hydro.neighbours = 50.0 "
        "(cloud.yaml:1:34), which it defaults to; leave it out to follow hydro.neighbours");
}

TEST_CASE("fallback: with the error policy a different given value is a located config error", "[config][fallback]") {
  const std::string e = error_with("hydro: {plugin: sph, neighbours: 50}\ndiagnostics: {plugin: jeans_monitor, neighbours: 64}\n",
                                   monitor_spec("hydro.neighbours", FallbackMismatch::error));
  CHECK(e == "cloud.yaml:2:50: diagnostics.neighbours: 64.0 differs from hydro.neighbours = 50.0 (cloud.yaml:1:34), "
             "which it defaults to; leave it out to follow hydro.neighbours");
  // the accept policy (run.seed for an IC's seed) takes the given value silently
  const RunConfig ok = resolve_with("hydro: {plugin: sph, neighbours: 50}\ndiagnostics: {plugin: jeans_monitor, neighbours: 64}\n",
                                    monitor_spec("hydro.neighbours", FallbackMismatch::accept));
  CHECK(ok.warnings.empty());
}

TEST_CASE("fallback: a fallback value outside this parameter's range is an error at the fallback's line", "[config][fallback]") {
  ParamSpec m("jeans_monitor", "test monitor");
  m.optional<double>("neighbours", 50.0, "neighbours").fallback("hydro.neighbours").max(60.0);
  const std::string e = error_with("hydro: {plugin: sph, neighbours: 64}\ndiagnostics: {plugin: jeans_monitor}\n", m);
  CHECK_THAT(e, Catch::Matchers::StartsWith("cloud.yaml:1:34: diagnostics.neighbours: the value of hydro.neighbours it "
                                            "defaults to is not allowed here: 64.0 is above the maximum 60.0"));
}

TEST_CASE("fallback: a spec naming a section or key that does not exist is an error of the spec", "[config][fallback]") {
  // an unknown section: an error even when that section is absent from the file and the key is given
  const std::string no_section =
      error_with("diagnostics: {plugin: jeans_monitor, neighbours: 50}\n", monitor_spec("hydr.neighbours"));
  CHECK_THAT(no_section, Catch::Matchers::Contains("diagnostics.neighbours: plugin 'jeans_monitor' declares that this "
                                                   "parameter defaults to hydr.neighbours, but there is no section 'hydr'"));
  CHECK_THAT(no_section, Catch::Matchers::Contains("an error in the plugin's describe()"));
  // a key the (present) hydro plugin does not declare
  const std::string no_key =
      error_with("hydro: {plugin: sph}\ndiagnostics: {plugin: jeans_monitor}\n", monitor_spec("hydro.neighbors"));
  CHECK_THAT(no_key, Catch::Matchers::Contains("cloud.yaml:2:14: diagnostics.neighbours: plugin 'jeans_monitor' "
                                               "declares that this parameter defaults to hydro.neighbors, but 'hydro' "
                                               "(plugin 'sph') has no key 'neighbors'"));
  // a core section's key is checked in every run
  CHECK_THAT(error_with("diagnostics: {plugin: jeans_monitor}\n", monitor_spec("run.neighbours")),
             Catch::Matchers::Contains("but 'run' has no key 'neighbours'"));
  // a list role cannot be named; a role resolved later cannot either
  CHECK_THAT(error_with("diagnostics: {plugin: jeans_monitor}\n", monitor_spec("cooling.neighbours")),
             Catch::Matchers::Contains("'cooling' may hold several modules"));
}

TEST_CASE("fallback: a role resolved after the parameter's own cannot be its fallback", "[config][fallback]") {
  ParamSpec eos("isothermal", "test eos");
  eos.optional<double>("mu", 2.33, "mu").fallback("hydro.neighbours");
  try {
    ConfigDocument::from_string("eos: {plugin: isothermal}\n", "cloud.yaml").resolve(
        [&](const std::string&, const std::string&, const SourceLocation&) { return eos; });
    FAIL("a fallback to a later role was accepted");
  } catch (const ConfigError& e) {
    CHECK_THAT(e.what(), Catch::Matchers::Contains("eos.mu: plugin 'isothermal' declares that this parameter defaults "
                                                   "to hydro.neighbours, but 'hydro' is resolved after 'eos'"));
  }
}

TEST_CASE("fallback: a key that is not section.key is refused when the spec is built", "[config][fallback]") {
  ParamSpec s("jeans_monitor", "test");
  CHECK_THROWS_WITH(s.optional<double>("neighbours", 50.0, "n").fallback("neighbours"),
                    Catch::Matchers::Contains("jeans_monitor.neighbours: fallback 'neighbours' must name one key of "
                                              "another section, as section.key"));
  CHECK_THROWS_AS(s.optional<double>("x", 1.0, "x").fallback("hydro."), Error);
  CHECK_THROWS_AS(s.optional<double>("y", 1.0, "y").fallback("a.b.c"), Error);
}
