// The ideal-gas EOS: P = (gamma - 1) rho u, c^2 = gamma P / rho, T = (gamma - 1) mu u / R0.
#include <catch2/catch.hpp>
#include <cloudfall/errors.hpp>
#include <cloudfall/state.hpp>
#include <cmath>
#include <limits>

#include "active_selection.hpp"
#include "ideal_gas_eos.hpp"

using namespace cloudfall;
using cloudfall::plugins::IdealGasEos;

namespace {
UnitSystem cloud_units() { return UnitSystem::from_mass_length(1e4 * constants::M_sun, 12.6 * constants::parsec); }
}  // namespace

TEST_CASE("ideal_gas: pressure and sound speed and temperature", "[eos][ideal_gas]") {
  State s;
  s.units = cloud_units();
  Particles& p = s.particles;
  p.resize(2);
  p.rho = {1.0, 2.0};
  p.u = {0.5, 0.1};  // code units (a Sod-like test)
  IdealGasEos eos(1.4, 2.33, 0.75, 0.25, s.units);
  eos.initialise(s);
  eos.update(s);
  for (std::size_t i = 0; i < 2; ++i) {
    // Pure arithmetic on the same numbers: 1e-15.
    CHECK(p.P[i] == Approx(0.4 * p.rho[i] * p.u[i]).epsilon(1e-15));
    CHECK(p.cs[i] == Approx(std::sqrt(1.4 * p.P[i] / p.rho[i])).epsilon(1e-15));
    // T by the cgs route: (gamma - 1) mu m_H u_cgs / k.
    const double T = 0.4 * 2.33 * constants::m_H * p.u[i] * s.units.specific_energy_erg_g / constants::k_B;
    CHECK(p.T[i] == Approx(T).epsilon(1e-13));
  }
}

TEST_CASE("ideal_gas: u from T where u is not given and u_of_T inverts T_of_u", "[eos][ideal_gas]") {
  State s;
  s.units = cloud_units();
  Particles& p = s.particles;
  p.resize(1);
  p.rho[0] = 1.0;
  p.T[0] = 70.0;
  p.u[0] = std::numeric_limits<double>::quiet_NaN();
  IdealGasEos eos(5.0 / 3.0, 2.33, 0.75, 0.25, s.units);
  eos.initialise(s);
  // u = zeta T / (gamma - 1) = 1.5 zeta T for gamma = 5/3; zeta(70 K) = 0.0726 (docs/physics/stability.md §6, 3 figures).
  CHECK(p.u[0] == Approx(1.5 * 0.0726).epsilon(1e-3));
  CHECK(p.T[0] == 70.0);
  eos.update(s);
  CHECK(p.T[0] == Approx(70.0).epsilon(1e-14));  // round trip through u: a few ulps
  CHECK(eos.T_of_u(eos.u_of_T(33.0, 1.0), 1.0) == Approx(33.0).epsilon(1e-15));
  CHECK(eos.evolves_energy());
  CHECK(eos.mean_molecular_weight(10, 1) == 2.33);
  p.u[0] = std::numeric_limits<double>::quiet_NaN();
  p.T[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(eos.initialise(s), Error);
}

TEST_CASE("ideal_gas: tabulate gives cgs values", "[eos][ideal_gas]") {
  IdealGasEos eos(5.0 / 3.0, 2.33, 0.75, 0.25, cloud_units());
  const Table t = eos.tabulate({{1e-21}, {100.0}});
  REQUIRE(t.rows.size() == 1);
  const double u = 1.5 * constants::k_B * 100.0 / (2.33 * constants::m_H);
  CHECK(t.rows[0][2] == Approx(u).epsilon(1e-12));
  CHECK(t.rows[0][3] == Approx(1e-21 * u / 1.5).epsilon(1e-12));
}

TEST_CASE("ideal_gas: composition queries: molecular hydrogen with the parameters' X and Y, mu its own",
          "[eos][ideal_gas][composition]") {
  const ParamSpec spec = IdealGasEos::describe();
  RunContext ctx;
  ctx.units = cloud_units();
  Params p(spec.name);
  for (const ParamDef& d : spec.params())
    if (d.default_value) p.set(d.name, *d.default_value, SourceLocation{}, false);
  const IdealGasEos defaults(p, ctx);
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
  const IdealGasEos given(p, ctx);
  CHECK(given.hydrogen_fraction() == 0.7);
  CHECK(given.helium_fraction() == 0.28);
  CHECK(given.mean_molecular_weight(70.0, 1.0) == 2.38);
  p.set("helium_fraction", 0.31, SourceLocation{"run.yaml", 7, 3, ""}, true);
  try {
    IdealGasEos bad(p, ctx);
    FAIL("X + Y > 1 was accepted");
  } catch (const ConfigError& e) {
    CHECK_THAT(e.what(), Catch::Matchers::Contains("run.yaml:7:3") && Catch::Matchers::Contains("exceeds 1"));
  }
}

// Individual time steps: update() computes P, c_s and T of the active gas only (the same numbers as
// a full update); the inactive particles keep theirs, bit for bit.
TEST_CASE("ideal_gas: individual time steps: update writes the active gas only", "[eos][ideal_gas]") {
  State s;
  s.units = cloud_units();
  Particles& p = s.particles;
  const std::size_t n = 50;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.rho[i] = 1.0 + 0.1 * static_cast<double>(i);
    p.u[i] = 0.2 + 0.01 * static_cast<double>(i);
  }
  IdealGasEos eos(1.4, 2.33, 0.75, 0.25, s.units);
  CHECK(eos.supports_individual_steps());
  eos.initialise(s);
  eos.update(s);
  const std::vector<double> P = p.P, cs = p.cs, T = p.T;
  cloudfall::testing::ActiveSelection sel;
  sel.select(ParticleType::Gas, n, [](std::size_t i) { return i % 4 == 1; });
  sel.install(s);
  for (std::size_t i = 0; i < n; ++i) p.P[i] = p.cs[i] = p.T[i] = -1.0;  // stale values
  eos.update(s);
  for (std::size_t i = 0; i < n; ++i) {
    INFO("particle " << i);
    const bool active = i % 4 == 1;
    CHECK(p.P[i] == (active ? P[i] : -1.0));
    CHECK(p.cs[i] == (active ? cs[i] : -1.0));
    CHECK(p.T[i] == (active ? T[i] : -1.0));
  }
}
