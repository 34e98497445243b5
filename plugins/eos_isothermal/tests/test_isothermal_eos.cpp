// The isothermal EOS: P = rho c^2, c^2 = R0 T / mu in code units, u kept at 3/2 c^2.
#include <catch2/catch.hpp>
#include <cloudfall/errors.hpp>
#include <cloudfall/state.hpp>
#include <cmath>
#include <limits>

#include "isothermal_eos.hpp"

using namespace cloudfall;
using cloudfall::plugins::IsothermalEos;

namespace {
// The paper's standard cloud units: M = 1e4 Msun, R = 12.6 pc.
UnitSystem cloud_units() { return UnitSystem::from_mass_length(1e4 * constants::M_sun, 12.6 * constants::parsec); }

void three_particles(State& s) {
  s.units = cloud_units();
  Particles& p = s.particles;
  p.resize(3);
  for (std::size_t i = 0; i < 3; ++i) {
    p.id[i] = static_cast<std::int64_t>(i);
    p.rho[i] = 0.5 + static_cast<double>(i);
    p.u[i] = std::numeric_limits<double>::quiet_NaN();
  }
  p.T = {70.0, 10.0, 140.0};
}
}  // namespace

TEST_CASE("isothermal: sound speed and pressure in code units (ML91 eq. 9.2)", "[eos][isothermal]") {
  State s;
  three_particles(s);
  IsothermalEos eos(std::nullopt, 2.33, 0.75, 0.25, s.units);
  eos.initialise(s);
  eos.update(s);
  const Particles& p = s.particles;
  for (std::size_t i = 0; i < 3; ++i) {
    // Independent cgs route: c^2 = k T / (mu m_H) in cm^2/s^2, divided by the code velocity^2.
    const double c2 = constants::k_B * p.T[i] / (2.33 * constants::m_H) / std::pow(s.units.velocity_cm_s, 2);
    // Two routes to the same product of constants: agreement to a few ulps, 1e-13.
    CHECK(p.cs[i] * p.cs[i] == Approx(c2).epsilon(1e-13));
    CHECK(p.P[i] == Approx(p.rho[i] * c2).epsilon(1e-13));
    CHECK(p.u[i] == Approx(1.5 * c2).epsilon(1e-13));  // the documented u convention
  }
  CHECK(p.T[0] == 70.0);  // each particle keeps its own initial temperature
  CHECK(p.T[1] == 10.0);
  // docs/physics/stability.md §6: zeta = T R R0 / (G M mu) = 0.0726 for the standard cloud at 70 K, mu = 2.33;
  // quoted to 3 figures, so 0.1%.
  CHECK(eos.zeta_per_kelvin() * 70.0 == Approx(0.0726).epsilon(1e-3));
  CHECK_FALSE(eos.evolves_energy());
}

TEST_CASE("isothermal: a given temperature overrides the particles' own", "[eos][isothermal]") {
  State s;
  three_particles(s);
  IsothermalEos eos(65.0, 2.33, 0.75, 0.25, s.units);
  eos.initialise(s);
  eos.update(s);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(s.particles.T[i] == 65.0);
    CHECK(s.particles.cs[i] == s.particles.cs[0]);
  }
  // update() does not depend on u: a drifted u is reset to 3/2 c^2.
  s.particles.u[1] = 123.0;
  eos.update(s);
  CHECK(s.particles.u[1] == Approx(1.5 * s.particles.cs[1] * s.particles.cs[1]).epsilon(1e-15));
}

TEST_CASE("isothermal: T from u where no temperature was given and u_of_T inverts T_of_u", "[eos][isothermal]") {
  State s;
  three_particles(s);
  s.particles.T[2] = std::numeric_limits<double>::quiet_NaN();
  s.particles.u[2] = 0.3;
  IsothermalEos eos(std::nullopt, 2.33, 0.75, 0.25, s.units);
  eos.initialise(s);
  CHECK(s.particles.u[2] == Approx(0.3).epsilon(1e-15));
  CHECK(eos.u_of_T(eos.T_of_u(0.3, 1.0), 1.0) == Approx(0.3).epsilon(1e-15));
  CHECK(eos.mean_molecular_weight(70, 1) == 2.33);
  // Neither T nor u: an error, not a silent default.
  s.particles.T[0] = std::numeric_limits<double>::quiet_NaN();
  s.particles.u[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(eos.initialise(s), Error);
}

TEST_CASE("isothermal: tabulate gives cgs values", "[eos][isothermal]") {
  IsothermalEos eos(std::nullopt, 2.33, 0.75, 0.25, cloud_units());
  const Table t = eos.tabulate({{1e-22, 1e-20}, {10.0, 70.0}});
  REQUIRE(t.rows.size() == 4);
  const auto& row = t.rows[1];  // rho = 1e-22, T = 70
  const double c2 = constants::k_B * 70.0 / (2.33 * constants::m_H);
  CHECK(row[3] == Approx(1e-22 * c2).epsilon(1e-12));  // P in dyn/cm^2
  CHECK(row[4] == Approx(std::sqrt(c2)).epsilon(1e-12));
}

TEST_CASE("isothermal: composition queries: molecular hydrogen with the parameters' X and Y, mu its own",
          "[eos][isothermal][composition]") {
  const ParamSpec spec = IsothermalEos::describe();
  RunContext ctx;
  ctx.units = cloud_units();
  Params p(spec.name);
  for (const ParamDef& d : spec.params())
    if (d.default_value) p.set(d.name, *d.default_value, SourceLocation{}, false);
  const IsothermalEos defaults(p, ctx);
  CHECK(defaults.hydrogen_fraction() == 0.75);  // ML91 sec. 3's X and Y, as the molecular EOS
  CHECK(defaults.helium_fraction() == 0.25);
  CHECK(defaults.hydrogen_fraction() + defaults.helium_fraction() <= 1.0);
  for (double T : {10.0, 70.0, 3000.0, 1e5}) {
    CHECK(defaults.atomic_fraction(T, 1e-3) == 0.0);  // no dissociation in this EOS
    CHECK(defaults.mean_molecular_weight(T, 1.0) == 2.33);  // the mu that sets P
  }
  p.set("hydrogen_fraction", 0.7, SourceLocation{}, true);
  p.set("helium_fraction", 0.28, SourceLocation{}, true);
  p.set("mu", 2.38, SourceLocation{}, true);
  const IsothermalEos given(p, ctx);
  CHECK(given.hydrogen_fraction() == 0.7);
  CHECK(given.helium_fraction() == 0.28);
  CHECK(given.mean_molecular_weight(70.0, 1.0) == 2.38);
  p.set("helium_fraction", 0.31, SourceLocation{"run.yaml", 7, 3, ""}, true);
  try {
    IsothermalEos bad(p, ctx);
    FAIL("X + Y > 1 was accepted");
  } catch (const ConfigError& e) {
    CHECK_THAT(e.what(), Catch::Matchers::Contains("run.yaml:7:3") && Catch::Matchers::Contains("exceeds 1"));
  }
}
