// `cloudfall describe` never prints a template that validation rejects: every plugin found in
// the build tree's plugin folder (its required keys, which the template leaves for the user,
// filled in), and a spec with the power unit erg/s, round-trip through the validator with their
// template as the run file's section.
#include <catch2/catch.hpp>

#include <string>

#include "cloudfall/role.hpp"
#include "cloudfall/roles.hpp"
#include "cloudfall_core/config.hpp"
#include "cloudfall_core/plugin_manager.hpp"
#include "cloudfall_core/config.hpp"

using namespace cloudfall;
using namespace cloudfall::core;

namespace {
const std::string kPlugins = std::string(CLOUDFALL_BINARY_DIR) + "/lib/cloudfall/plugins";
const std::string kIc = "initial_conditions: {plugin: random_sphere, particles: 50}\n";

ParamSpec heating_spec() {
  ParamSpec s("heat", "test: constant heating");
  s.optional<double>("Gamma", 1e-26, "heating rate per particle").unit("erg/s").min(0.0);
  s.optional<double>("Lambda", 1e-27, "cooling coefficient").unit("erg cm^3/s");
  s.optional<std::vector<double>>("temperatures", std::vector<double>{10, 100}, "table nodes").unit("K");
  s.optional_unset<double>("floor", "temperature floor").unit("K");
  return s;
}
}  // namespace

TEST_CASE("the template of a spec with erg/s validates as printed", "[describe]") {
  const std::string yaml = kIc + yaml_template(heating_spec(), "cooling");
  CHECK(yaml.find("Gamma: 1e-26 erg/s") != std::string::npos);
  auto lookup = [](const std::string& r, const std::string& name, const SourceLocation& w) -> ParamSpec {
    if (r == "cooling" && name == "heat") return heating_spec();
    if (r == "initial_conditions") {
      ParamSpec s("random_sphere", "test");
      s.optional<long long>("particles", 10, "n");
      return s;
    }
    throw ConfigError(w.str() + ": no plugin " + name);
  };
  INFO(yaml);
  RunConfig c = ConfigDocument::from_string(yaml, "template.yaml").resolve(lookup);
  CHECK(c.find("cooling")->params.get<double>("Gamma") == Approx(1e-26));
}

TEST_CASE("every shipped plugin's describe template validates", "[describe]") {
  PluginManager pm({kPlugins});
  const auto plugins = pm.list_all();
  REQUIRE(plugins.size() >= 3);
  for (const auto& p : plugins) {
    const ParamSpec spec = p.descriptor->describe();
    std::string section = yaml_template(spec, role_info(p.role).section);
    // A required key has no value in the template (the user must give one): fill in 1 in its unit.
    for (const auto& d : spec.params()) {
      if (!d.required) continue;
      const std::string key = "\n  " + d.name + ": ";
      const std::size_t at = section.find(key);
      REQUIRE(at != std::string::npos);
      const bool plain = d.unit.empty() || d.unit == "1" || d.unit == "code";
      section.insert(at + key.size(), "1" + (plain ? std::string() : " " + d.unit));
    }
    const std::string yaml = (p.role == "initial_conditions" ? "" : kIc) + section;
    INFO(p.name << ":\n" << yaml);
    CHECK_NOTHROW(ConfigDocument::from_string(yaml, p.name + ".yaml")
                      .resolve([&](const std::string& r, const std::string& n, const SourceLocation& w) { return pm.describe(r, n, w); }));
  }
}
