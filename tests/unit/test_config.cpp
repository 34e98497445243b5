// Configuration: validation against declared specs, the error messages and their locations.
#include <catch2/catch.hpp>

#include <string>

#include "cloudfall_core/config.hpp"

using namespace cloudfall;
using namespace cloudfall::core;

namespace {

ParamSpec cooling_spec() {
  ParamSpec s("h2_co", "test cooling");
  s.optional<double>("co_abundance", 8.5e-5, "CO number fraction relative to n_tot").min(0.0);
  s.optional<bool>("cosmic_rays", false, "cosmic-ray heating");
  s.optional<std::string>("co_exponent", "half", "n_cr exponent").choices({"half", "three_quarters"});
  return s;
}

ParamSpec ic_spec() {
  ParamSpec s("random_sphere", "test sphere");
  s.optional<long long>("particles", 1000, "number of particles").min(1);
  s.optional<double>("temperature", 10.0, "initial temperature").unit("K").min(0.0);
  s.optional_unset<double>("v_equator", "equatorial velocity").unit("km/s");
  s.optional<long long>("seed", 1, "seed").fallback("run.seed");
  s.required<double>("radius", "cloud radius").unit("pc");
  s.optional<Vec3>("centre", Vec3(0, 0, 0), "centre");
  return s;
}

ParamSpec lookup(const std::string& r, const std::string& name, const SourceLocation& where) {
  if (r == "cooling" && name == "h2_co") return cooling_spec();
  if (r == "initial_conditions" && name == "random_sphere") return ic_spec();
  throw ConfigError(where.str() + ": " + r + ".plugin: unknown plugin '" + name + "'");
}

RunConfig resolve(const std::string& yaml, const std::vector<Override>& ov = {}) {
  return ConfigDocument::from_string(yaml, "cloud.yaml", ov).resolve(lookup);
}

std::string error_of(const std::string& yaml, const std::vector<Override>& ov = {}) {
  try {
    resolve(yaml, ov);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kGood = R"(run: {end_time: 0.9, seed: 7}
units: {mass: 1.0e4 Msun, length: 12.6 pc}
initial_conditions: {plugin: random_sphere, radius: 1 pc, temperature: 70 K, v_equator: 2.2 km/s}
cooling:
  plugin: h2_co
  co_abundance: 1.0e-4
)";

}  // namespace

TEST_CASE("a valid file resolves with every default filled and quantities converted", "[config]") {
  RunConfig c = resolve(kGood);
  CHECK(c.run.get<double>("end_time") == 0.9);
  CHECK(c.run.get<long long>("max_steps") == 1000000);  // default
  CHECK(c.units.get<double>("mass") == 1.0e4);
  const ModuleSelection* ic = c.find("initial_conditions");
  REQUIRE(ic);
  CHECK(ic->plugin == "random_sphere");
  CHECK(ic->params.get<double>("temperature") == 70.0);
  CHECK(ic->params.get<double>("v_equator") == 2.2);
  CHECK(ic->params.get<long long>("seed") == 7);  // falls back to run.seed
  CHECK_FALSE(ic->params.given("seed"));
  CHECK(ic->params.given("temperature"));
  CHECK(ic->params.location("temperature").line == 3);
  const ModuleSelection* cool = c.find("cooling");
  REQUIRE(cool);
  CHECK(cool->params.get<double>("co_abundance") == 1.0e-4);
  CHECK(cool->params.get<bool>("cosmic_rays") == false);
  CHECK(c.resolved_yaml.find("max_steps: 1000000") != std::string::npos);
  CHECK(c.resolved_yaml.find("cosmic_rays: false") != std::string::npos);
  // The resolved YAML is itself a valid run file that resolves to the same values.
  RunConfig again = ConfigDocument::from_string(c.resolved_yaml, "resolved.yaml").resolve(lookup);
  CHECK(again.find("initial_conditions")->params.get<double>("temperature") == 70.0);
  CHECK(again.find("cooling")->params.get<double>("co_abundance") == 1.0e-4);
}

TEST_CASE("quantities in other units are converted to the declared unit", "[config]") {
  RunConfig c = resolve(R"(initial_conditions: {plugin: random_sphere, radius: 3.0857e18 cm, v_equator: 1000 m/s}
)");
  CHECK(c.find("initial_conditions")->params.get<double>("radius") == Approx(1.0).epsilon(1e-12));
  CHECK(c.find("initial_conditions")->params.get<double>("v_equator") == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("an unknown key names file:line:column and the nearest valid key", "[config]") {
  std::string e = error_of(R"(cooling:
  plugin: h2_co
  co_abundence: 1.0e-4
)");
  CHECK(e.find("cloud.yaml:3:3: cooling.co_abundence: unknown key; did you mean 'co_abundance'?") !=
        std::string::npos);
  CHECK(e.find("valid: co_abundance, cosmic_rays, co_exponent") != std::string::npos);
}

TEST_CASE("an unknown section is reported with a suggestion", "[config]") {
  std::string e = error_of("gravty: {plugin: direct}\n");
  CHECK(e.find("cloud.yaml:1:1: gravty: unknown section; did you mean 'gravity'?") != std::string::npos);
}

TEST_CASE("a wrong type names the key, its line and what is allowed", "[config]") {
  std::string e = error_of(R"(cooling: {plugin: h2_co, cosmic_rays: maybe}
)");
  CHECK(e.find("cloud.yaml:1:39: cooling.cosmic_rays: expected true or false, got 'maybe'") != std::string::npos);
  e = error_of("run:\n  max_steps: 12.5\n");
  CHECK(e.find("cloud.yaml:2:14: run.max_steps: expected an integer, got '12.5'") != std::string::npos);
  e = error_of("run:\n  end_time: soon\n");
  CHECK(e.find("cloud.yaml:2:13: run.end_time: expected a number") != std::string::npos);
}

TEST_CASE("an out-of-range value names the bound and the doc", "[config]") {
  std::string e = error_of(R"(cooling:
  plugin: h2_co
  co_abundance: -5
)");
  CHECK(e.find("cloud.yaml:3:17: cooling.co_abundance: -5.0 is below the minimum 0.0") != std::string::npos);
  CHECK(e.find("CO number fraction relative to n_tot") != std::string::npos);
  e = error_of("cooling: {plugin: h2_co, co_exponent: quarter}\n");
  CHECK(e.find("'quarter' is not allowed") != std::string::npos);
  CHECK(e.find("half, three_quarters") != std::string::npos);
}

TEST_CASE("a unit of the wrong dimension or an unknown unit is refused", "[config]") {
  std::string e = error_of("initial_conditions: {plugin: random_sphere, radius: 1, temperature: 70 pc}\n");
  CHECK(e.find("initial_conditions.temperature: '70 pc' is a length, expected a temperature") != std::string::npos);
  e = error_of("initial_conditions: {plugin: random_sphere, radius: 1, temperature: 70 kelvin}\n");
  CHECK(e.find("unknown unit 'kelvin' (accepted for a temperature: K)") != std::string::npos);
}

TEST_CASE("a missing required key is reported at its section", "[config]") {
  std::string e = error_of("initial_conditions:\n  plugin: random_sphere\n");
  CHECK(e.find("cloud.yaml:2:3: initial_conditions.radius: missing required key (cloud radius") != std::string::npos);
}

TEST_CASE("every error is reported at once", "[config]") {
  std::string e = error_of(R"(run: {end_tme: 1}
cooling: {plugin: h2_co, co_abundance: -1, cosmic_rays: 3}
)");
  CHECK(e.find("run.end_tme") != std::string::npos);
  CHECK(e.find("cooling.co_abundance") != std::string::npos);
  CHECK(e.find("cooling.cosmic_rays") != std::string::npos);
  CHECK(std::count(e.begin(), e.end(), '\n') == 2);
}

TEST_CASE("malformed YAML gives the line and column", "[config]") {
  try {
    ConfigDocument::from_string("run: {end_time: 1\nunits: [\n", "bad.yaml");
    FAIL("no error");
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    CHECK(m.rfind("bad.yaml:", 0) == 0);
    CHECK(m.find("malformed YAML") != std::string::npos);
  }
  CHECK_THROWS_WITH(ConfigDocument::load("/nonexistent/run.yaml"), Catch::Contains("no such file"));
  CHECK_THROWS_WITH(ConfigDocument::from_string("- 1\n- 2\n", "list.yaml"), Catch::Contains("must be a mapping"));
}

TEST_CASE("command-line overrides (--set) change any key and are named as the origin of their errors", "[config]") {
  RunConfig c = resolve(kGood, {parse_override("initial_conditions.temperature=65 K"),
                                parse_override("run.max_steps=0"), parse_override("gravity.plugin=none")});
  CHECK(c.find("initial_conditions")->params.get<double>("temperature") == 65.0);
  CHECK(c.run.get<long long>("max_steps") == 0);
  std::string e = error_of(kGood, {parse_override("cooling.co_abundance=-1")});
  CHECK(e.find("--set cooling.co_abundance: cooling.co_abundance: -1.0 is below the minimum") != std::string::npos);
  CHECK_THROWS_WITH(parse_override("novalue"), Catch::Contains("expected section.key=value"));
}

TEST_CASE("an unknown plugin is reported through the lookup", "[config]") {
  std::string e = error_of("cooling: {plugin: h3_co}\n");
  CHECK(e.find("cloud.yaml:1:19: cooling.plugin: unknown plugin 'h3_co'") != std::string::npos);
}

TEST_CASE("plugin: none switches a role off", "[config]") {
  RunConfig c = resolve("cooling: {plugin: none}\ninitial_conditions: {plugin: random_sphere, radius: 1}\n");
  CHECK(c.find("cooling") == nullptr);
  // Switching a role off (often `--set cooling.plugin=none`) drops the section's other keys with a note.
  RunConfig off = resolve("cooling: {plugin: none, co_abundance: 1}\ninitial_conditions: {plugin: random_sphere, radius: 1}\n");
  CHECK(off.find("cooling") == nullptr);
  REQUIRE(off.warnings.size() == 1);
  CHECK(off.warnings[0].find("cooling: plugin: none switches the cooling role off; its other keys are ignored (co_abundance)") !=
        std::string::npos);
  RunConfig set_off = resolve("cooling: {plugin: h2_co, co_abundance: 1}\ninitial_conditions: {plugin: random_sphere, radius: 1}\n",
                              {parse_override("cooling.plugin=none")});
  CHECK(set_off.find("cooling") == nullptr);
  CHECK(set_off.warnings.size() == 1);
}

TEST_CASE("a list of initial conditions is applied in order", "[config]") {
  RunConfig c = resolve(R"(initial_conditions:
  - {plugin: random_sphere, radius: 1, particles: 10}
  - {plugin: random_sphere, radius: 2, particles: 20}
)",
                        {parse_override("initial_conditions.1.particles=30")});
  std::vector<long long> counts;
  for (const auto& m : c.modules)
    if (m.role == "initial_conditions") counts.push_back(m.params.get<long long>("particles"));
  CHECK(counts == std::vector<long long>{10, 30});
}

TEST_CASE("nearest_word suggests close spellings only", "[config]") {
  CHECK(nearest_word("levls", {"levels", "cells"}) == "levels");
  CHECK(nearest_word("zzzzzz", {"levels", "cells"}).empty());
}
