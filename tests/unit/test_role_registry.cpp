// The open role registry (issue 9 item 1): a role defined by a test fixture is loaded, validated,
// described and scheduled without any change to the core.
#include <catch2/catch.hpp>

#include <cloudfall/roles.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cloudfall_core/config.hpp"
#include "cloudfall_core/plugin_manager.hpp"
#include "cloudfall_core/simulation.hpp"
#include "tracer_role.hpp"

using namespace cloudfall;
using namespace cloudfall::core;
namespace fs = std::filesystem;

namespace {

const std::string kFixtures = std::string(CLOUDFALL_BINARY_DIR) + "/tests/fixtures";

void register_tracer_once() {
  if (!find_role("tracer")) register_role(fixtures::Tracer::role_info());
}

std::string write_run(const std::string& name, const std::string& body) {
  const fs::path dir = fs::path(CLOUDFALL_BINARY_DIR) / "tests" / "role_registry";
  fs::create_directories(dir);
  const fs::path f = dir / (name + ".yaml");
  std::ofstream(f) << "plugin_path: " << kFixtures << "\n" << body;
  return f.string();
}

std::string config_error(const std::string& file) {
  try {
    RunOptions o;
    o.config_file = file;
    prepare_run(o);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("role registry: the built-in roles in resolution order, with their sections and prefixes", "[roles]") {
  std::vector<std::string> names;
  for (const auto& r : roles()) names.push_back(r.name);
  REQUIRE(names.size() >= 9);
  const std::vector<std::string> builtin(names.begin(), names.begin() + 9);
  CHECK(builtin == std::vector<std::string>{"initial_conditions", "eos", "hydro", "gravity", "heating", "cooling",
                                            "sinks", "integrator", "diagnostics"});
  CHECK(role_info("sinks").prefix == "sinks");
  CHECK_FALSE(role_info("sinks").list);
  CHECK(role_info("initial_conditions").prefix == "ic");
  CHECK(role_info("heating").list);
  CHECK(role_info("cooling").max_modules == 1);
  CHECK_FALSE(role_info("gravity").list);
  CHECK(PluginManager::library_file("gravity", "direct") == "libcf_gravity_direct.so");
  CHECK_THROWS_WITH(role_info("sinkz"), Catch::Contains("unknown role 'sinkz'") && Catch::Contains("gravity"));
}

TEST_CASE("role registry: a role taken twice, or without its class test, is refused", "[roles]") {
  RoleInfo dup = Gravity::role_info();
  CHECK_THROWS_WITH(register_role(dup), Catch::Contains("already registered"));
  RoleInfo prefix = fixtures::Tracer::role_info();
  prefix.name = prefix.section = "tracer2";
  prefix.prefix = "ic";
  CHECK_THROWS_WITH(register_role(prefix), Catch::Contains("prefix 'ic' already belongs to role 'initial_conditions'"));
  RoleInfo no_test = fixtures::Tracer::role_info();
  no_test.name = no_test.section = no_test.prefix = "tracer3";
  no_test.is_instance = nullptr;
  CHECK_THROWS_WITH(register_role(no_test), Catch::Contains("no is_instance test"));
}

TEST_CASE("role registry: a fixture role is validated like a built-in one", "[roles]") {
  register_tracer_once();
  const std::string common = "initial_conditions: {plugin: random_sphere, particles: 50}\nrun: {max_steps: 2, dt_max: 0.01}\n";
  // a typo in the fixture plugin's key: located, with the nearest key
  const std::string typo = config_error(write_run("typo", common + "tracer: {plugin: counter, evry: 2}\n"));
  CHECK(typo.find("tracer.evry: unknown key; did you mean 'every'?") != std::string::npos);
  // an unknown plugin of the role lists those found
  const std::string unknown = config_error(write_run("unknown", common + "tracer: {plugin: countr}\n"));
  CHECK(unknown.find("tracer.plugin: unknown plugin 'countr'; did you mean 'counter'?") != std::string::npos);
  // a list (the role allows one)
  CHECK(config_error(write_run("list", common + "tracer: [{plugin: counter}, {plugin: counter, every: 2}]\n")).empty());
}

TEST_CASE("role registry: a fixture role is described", "[roles]") {
  register_tracer_once();
  PluginManager pm({kFixtures});
  const ParamSpec spec = pm.describe("tracer", "counter");
  std::ostringstream os;
  describe_plugin(os, spec, "tracer");
  CHECK(os.str().find("counter (tracer): counts the steps") != std::string::npos);
  CHECK(os.str().find("tracer:\n  plugin: counter\n  every: 1") != std::string::npos);
}

TEST_CASE("role registry: a fixture role is scheduled after every step", "[roles]") {
  register_tracer_once();
  const fs::path out = fs::path(CLOUDFALL_BINARY_DIR) / "tests" / "role_registry" / "run";
  fs::remove_all(out);
  RunOptions o;
  o.config_file = write_run("run", "initial_conditions: {plugin: random_sphere, particles: 50}\n"
                                   "run: {max_steps: 4, dt_max: 0.01, end_time: 1}\n"
                                   "output: {dir: " + out.string() + ", snapshot_interval: 0}\n"
                                   "tracer: [{plugin: counter}, {plugin: counter, every: 2}]\n");
  o.quiet = true;
  REQUIRE(run_simulation(o) == 4);  // stopped at run.max_steps before run.end_time
  std::ifstream stats(out / "stats.csv");
  std::string header, line, last;
  std::getline(stats, header);
  CHECK(header.find(",tracer.calls") != std::string::npos);
  while (std::getline(stats, line)) last = line;
  // both counters share the metric column (same name): the later one in list order (every 2) wins
  CHECK(last.substr(last.rfind(',') + 1) == "2");
  CHECK(last.rfind("4,", 0) == 0);  // the row of step 4
}
