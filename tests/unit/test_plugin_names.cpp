// Plugin-name mistakes are told once, naming the file, what it calls itself and how to rename it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "cloudfall/roles.hpp"
#include "cloudfall_core/plugin_manager.hpp"

using namespace cloudfall;
using namespace cloudfall::core;

namespace {
const std::string kFixtures = std::string(CLOUDFALL_BINARY_DIR) + "/tests/fixtures";
const std::string kNaming = kFixtures + "/naming";

std::string error_of(PluginManager& pm, const std::string& r, const std::string& name) {
  try {
    pm.find(r, name);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::string all_warnings(const PluginManager& pm) {
  std::string w;
  for (const auto& x : pm.warnings()) w += x + "\n";
  return w;
}
}  // namespace

TEST_CASE("a library named after one plugin that registers another: one error with the rename", "[plugins]") {
  PluginManager pm({kFixtures});
  SECTION("asked for by its file name") {
    const std::string e = error_of(pm, "hydro", "misnamed");
    CHECK(has(e, "libcf_hydro_misnamed.so calls itself 'other_name', not 'misnamed'"));
    CHECK(has(e, "rename libcf_hydro_misnamed.so to libcf_hydro_other_name.so"));
    CHECK(has(e, "CLOUDFALL_PLUGIN(Class, \"misnamed\""));
  }
  SECTION("asked for by the name it registers") {
    const std::string e = error_of(pm, "hydro", "other_name");
    CHECK(has(e, "libcf_hydro_misnamed.so registers 'other_name' in the hydro role"));
    CHECK(has(e, "rename libcf_hydro_misnamed.so to libcf_hydro_other_name.so"));
    CHECK_FALSE(has(e, "unknown plugin"));
    CHECK_FALSE(has(e, "did you mean"));
  }
}

TEST_CASE("a library with another role's prefix is told which role it plays", "[plugins]") {
  PluginManager pm({kNaming});
  const std::string e = error_of(pm, "gravity", "wrong_prefix");
  CHECK(has(e, "gravity.plugin: "));
  CHECK(has(e, "libcf_hydro_wrong_prefix.so registers 'wrong_prefix' in the gravity role"));
  CHECK(has(e, "rename libcf_hydro_wrong_prefix.so to libcf_gravity_wrong_prefix.so"));
  CHECK_FALSE(has(e, "unknown plugin"));
  const std::string h = error_of(pm, "hydro", "wrong_prefix");
  CHECK(has(h, "plays the gravity role, not hydro"));
  CHECK(has(h, "libcf_gravity_wrong_prefix.so"));
  pm.list_all();  // `cloudfall plugins` lists it, and says a run cannot select it so
  CHECK(has(all_warnings(pm), "a run cannot select 'wrong_prefix' under this file name"));
}

TEST_CASE("a plugin file without the cf_ prefix is not silently ignored", "[plugins]") {
  PluginManager pm({kNaming});
  pm.list_all();
  const std::string w = all_warnings(pm);
  CHECK(has(w, "ignored " + kNaming + "/libgravity_unprefixed.so"));
  CHECK(has(w, "rename libgravity_unprefixed.so to libcf_gravity_unprefixed.so"));
  PluginManager run({kNaming});
  const std::string e = error_of(run, "gravity", "unprefixed");
  CHECK(has(e, "rename libgravity_unprefixed.so to libcf_gravity_unprefixed.so"));
  CHECK_FALSE(has(e, "unknown plugin"));
}

TEST_CASE("a library without the registration macro is told to add CLOUDFALL_PLUGIN", "[plugins]") {
  PluginManager pm({kNaming});
  const std::string e = error_of(pm, "gravity", "no_macro");
  CHECK(has(e, "libcf_gravity_no_macro.so is not a cloudfall plugin: it exports no cloudfall_plugin_stamp"));
  CHECK(has(e, "CLOUDFALL_PLUGIN(Class, \"name\", \"version\")"));
}

TEST_CASE("a correctly named plugin gives no naming warning", "[plugins]") {
  PluginManager pm({kFixtures});
  pm.find("gravity", "throwing");
  CHECK(all_warnings(pm).empty());
}
