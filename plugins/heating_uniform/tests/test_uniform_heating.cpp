// The `uniform` heating plugin: the rate it adds, and a whole run whose energy books balance
// (e_tot + e_rad conserved, e_rad < 0 for heating), alone and beside the h2_co cooling.
#include <catch2/catch.hpp>

#include <cloudfall/testing.hpp>

#include <filesystem>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "cloudfall_core/simulation.hpp"
#include "uniform_heating.hpp"

using namespace cloudfall;
using cloudfall::plugins::UniformHeating;
namespace fs = std::filesystem;

namespace {

std::string run(const std::string& name, const std::string& body) {
  const fs::path dir = fs::path(CLOUDFALL_BINARY_DIR) / "tests" / "heating_uniform";
  fs::create_directories(dir);
  const fs::path out = dir / name;
  fs::remove_all(out);
  const fs::path file = dir / (name + ".yaml");
  std::ofstream(file) << body << "output: {dir: " << out.string() << ", snapshot_interval: 0}\n";
  core::RunOptions o;
  o.config_file = file.string();
  o.quiet = true;
  REQUIRE(core::run_simulation(o) == 0);
  return (out / "stats.csv").string();
}

}  // namespace

TEST_CASE("uniform heating: adds the rate in code units, and nothing at or above the ceiling", "[heating]") {
  const RunContext ctx = testing::cloud_context();
  const UniformHeating heating(testing::resolve_params(UniformHeating::describe(), {{"rate", 1e-3}}), ctx);
  CHECK(heating.rate_code() == Approx(1e-3 * ctx.units.time_s / ctx.units.specific_energy_erg_g).epsilon(1e-14));
  UniformHeating capped(
      testing::resolve_params(UniformHeating::describe(), {{"rate", 1e-3}, {"temperature_ceiling", 20.0}}), ctx);
  State s;
  s.particles.resize(2);
  s.particles.T = {10.0, 30.0};
  s.particles.dudt = {0.5, 0.5};
  capped.heat(s);
  CHECK(s.particles.dudt[0] == 0.5 + capped.rate_code());
  CHECK(s.particles.dudt[1] == 0.5);
}

TEST_CASE("uniform heating: u grows as u0 + Gamma t and e_tot + e_rad is conserved", "[heating]") {
  // No hydro and no gravity: every particle's u is u0 + rate t exactly (the predictor-corrector
  // integrates a constant rate exactly), so e_therm(t) - e_therm(0) = M rate t and e_rad = -M rate t.
  const auto s = testing::read_stats_csv(run("alone", "initial_conditions: {plugin: random_sphere, particles: 64, temperature: 10 K}\n"
                                         "eos: {plugin: ideal_gas}\n"
                                         "heating: {plugin: uniform, rate: 1e-4 erg/g/s}\n"
                                         "run: {end_time: 0.5, dt_max: 0.05}\n"));
  const RunContext ctx = testing::cloud_context();
  const double rate = 1e-4 * ctx.units.time_s / ctx.units.specific_energy_erg_g;  // total mass 1
  const auto& t = s.at("time");
  const auto& et = s.at("e_therm");
  const auto& er = s.at("e_rad");
  REQUIRE(t.size() > 5);
  for (std::size_t k = 1; k < t.size(); ++k) {
    // a row's energies are those of the step's midpoint; e_rad is paired with that instant
    CHECK(et[k] + er[k] == Approx(et[0]).epsilon(1e-9));
    CHECK(er[k] < 0);
  }
  CHECK(et.back() - et[0] == Approx(rate * (t.back() - 0.5 * (t.back() - t[t.size() - 2]))).epsilon(1e-6));
}

TEST_CASE("uniform heating beside h2_co cooling: both act and the energy books still balance", "[heating]") {
  // Heating in the one implicit solve's Q: the gas settles where Lambda(T) = Gamma, and the booked
  // net loss e_rad keeps e_tot + e_rad constant to the solver's tolerance.
  const std::string common =
      "initial_conditions: {plugin: random_sphere, particles: 64, temperature: 30 K}\n"
      "eos: {plugin: molecular}\nhydro: {plugin: sph}\ncooling: {plugin: h2_co}\nrun: {end_time: 0.3, dt_max: 0.01}\n";
  const auto cooled = testing::read_stats_csv(run("cooling_only", common));
  const auto heated = testing::read_stats_csv(run("cooling_and_heating", common + "heating: {plugin: uniform, rate: 2e-4 erg/g/s}\n"));
  CHECK(heated.at("t_max").back() > cooled.at("t_max").back());
  // With SPH the books also carry the integrator's error: bounded by 1e-3 of the initial thermal
  // energy over 30 steps (the unheated run's own drift is of the same order).
  const auto& e = heated.at("e_tot");
  const auto& er = heated.at("e_rad");
  const double e0 = heated.at("e_therm").front();
  for (std::size_t k = 1; k < e.size(); ++k) CHECK(std::abs(e[k] + er[k] - e.front()) < 1e-3 * e0);
  CHECK(er.back() < cooled.at("e_rad").back());  // heating is booked as negative loss
}
