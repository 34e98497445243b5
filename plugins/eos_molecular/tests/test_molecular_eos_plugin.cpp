// The `molecular` EOS plugin class: parameters, fields, unit conversion, update.
#include <catch2/catch.hpp>

#include <cloudfall/errors.hpp>
#include <cloudfall/state.hpp>
#include <cloudfall/units.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "molecular_eos.hpp"
#include "molecular_eos_physics.hpp"
#include <cloudfall/testing.hpp>

using namespace cloudfall;
using cloudfall::testing::resolve_params;

namespace {

using testing::cloud_units;
RunContext context() { return testing::cloud_context(); }

}  // namespace

TEST_CASE("molecular EOS: every parameter has a doc, defaults are ML91's", "[eos][plugin]") {
  const ParamSpec spec = plugins::MolecularEos::describe();
  CHECK(spec.name == "molecular");
  for (const ParamDef& d : spec.params()) {
    INFO(d.name);
    CHECK_FALSE(d.doc.empty());
    CHECK(d.default_value.has_value());
  }
  CHECK(std::get<double>(*spec.find("hydrogen_fraction")->default_value) == 0.75);
  CHECK(std::get<std::string>(*spec.find("ortho_para")->default_value) == "equilibrium");
}

TEST_CASE("molecular EOS: X + Y > 1 is a configuration error", "[eos][plugin]") {
  const auto p = resolve_params(plugins::MolecularEos::describe(),
                                {{"hydrogen_fraction", 0.8}, {"helium_fraction", 0.25}});
  CHECK_THROWS_AS(plugins::MolecularEos(p, context()), ConfigError);
}

TEST_CASE("molecular EOS: initialise and update at the standard cloud", "[eos][plugin]") {
  plugins::MolecularEos eos(resolve_params(plugins::MolecularEos::describe()), context());
  const UnitSystem U = cloud_units();
  State s;
  s.units = U;
  eos.declare_fields(s.particles);
  eos.setup(s);
  Particles& p = s.particles;
  p.resize(4);
  const double rho_cgs[4] = {8.077e-23, 8.077e-23, 100 * constants::m_H / 0.75, 1e-18};
  const double T[4] = {70.0, 10.0, 1000.0, 3000.0};
  for (std::size_t i = 0; i < 4; ++i) {
    p.rho[i] = rho_cgs[i] / U.density_g_cm3;
    p.T[i] = T[i];
    p.u[i] = std::numeric_limits<double>::quiet_NaN();
  }
  eos.initialise(s);
  const molecular::MolecularGasParams gas;
  const double* y = p.field(plugins::MolecularEos::dissociation_field);
  const double* mu = p.field(plugins::MolecularEos::mu_field);
  // docs/physics/molecular_eos.md §10: u(70 K) = 6.1378e9 erg/g
  CHECK(p.u[0] * U.specific_energy_erg_g == Approx(6.1378e9).epsilon(1e-5));
  for (std::size_t i = 0; i < 4; ++i) {
    INFO("particle " << i);
    CHECK(p.T[i] == Approx(T[i]).epsilon(1e-8));  // u from T, then T from u again
    CHECK(p.u[i] * U.specific_energy_erg_g == Approx(molecular::u_of_T(T[i], rho_cgs[i], gas)).epsilon(1e-7));
    CHECK(p.P[i] * U.pressure_dyn_cm2 == Approx(molecular::pressure(T[i], rho_cgs[i], gas)).epsilon(1e-7));
    const double cs = std::sqrt(molecular::adiabatic_index(T[i], rho_cgs[i], gas) *
                                molecular::pressure(T[i], rho_cgs[i], gas) / rho_cgs[i]);
    CHECK(p.cs[i] * U.velocity_cm_s == Approx(cs).epsilon(1e-6));
    CHECK(y[i] == Approx(molecular::dissociation_fraction(T[i], rho_cgs[i], gas)).margin(1e-7));
    CHECK(mu[i] == Approx(eos.mean_molecular_weight(T[i], p.rho[i])).epsilon(1e-7));
    // the role's u_of_T / T_of_u pair in code units
    CHECK(eos.T_of_u(eos.u_of_T(T[i], p.rho[i]), p.rho[i]) == Approx(T[i]).epsilon(1e-9));
  }
  CHECK(y[2] == Approx(0.359).margin(5e-4));  // docs/physics/molecular_eos.md §10
  CHECK(mu[0] == Approx(2.2857).margin(5e-5));
  CHECK(s.metric(plugins::MolecularEos::out_of_range_metric) == 0.0);

  // a negative energy is clamped to the table floor and counted, not NaN
  p.u[1] = -1.0;
  eos.update(s);
  CHECK(p.T[1] == eos.table().T_min());
  CHECK(std::isfinite(p.P[1]));
  CHECK(s.metric(plugins::MolecularEos::out_of_range_metric) == 1.0);
}

TEST_CASE("molecular EOS: tabulate gives cgs rows", "[eos][plugin]") {
  const plugins::MolecularEos eos(resolve_params(plugins::MolecularEos::describe()), context());
  const Table t = eos.tabulate({{1e-22}, {70.0, 1000.0}});
  REQUIRE(t.rows.size() == 2);
  REQUIRE(t.columns == std::vector<std::string>{"rho", "T", "u", "P", "mu", "y", "gamma_eff", "c_s", "gamma_u",
                                                "f_tot"});
  CHECK(t.rows[0][2] == Approx(6.1378e9).epsilon(1e-5));  // u
  CHECK(t.rows[0][8] == Approx(1.4116).margin(5e-5));      // gamma_u
  CHECK(t.rows[0][4] == Approx(2.2857).margin(5e-5));      // mu, eq. 3.12 with X = 0.75
}

TEST_CASE("molecular EOS: composition queries are its X, Y and the dissociation of eq. 3.4",
          "[eos][plugin][composition]") {
  const auto p = resolve_params(plugins::MolecularEos::describe(),
                                {{"hydrogen_fraction", 0.7}, {"helium_fraction", 0.28}});
  const plugins::MolecularEos eos(p, context());
  const Eos& role = eos;  // through the role's interface, as a cooling module sees it
  CHECK(role.hydrogen_fraction() == 0.7);
  CHECK(role.helium_fraction() == 0.28);
  CHECK(role.hydrogen_fraction() + role.helium_fraction() <= 1.0);
  const molecular::MolecularGasParams& gas = eos.table().gas();
  const double rho_unit = cloud_units().density_g_cm3;
  for (double rho_cgs : {1e-22, 1e-18, 1e-14}) {
    for (double T : {10.0, 1000.0, 1500.0, 2500.0, 5000.0, 2e4}) {
      INFO("rho = " << rho_cgs << " g/cm^3, T = " << T << " K");
      const double rho = rho_cgs / rho_unit;
      const double y = role.atomic_fraction(T, rho);
      CHECK(y == molecular::dissociation_fraction(T, rho_cgs, gas));  // eq. 3.4, the same function
      CHECK(y >= 0.0);
      CHECK(y <= 1.0);
      // eq. 3.12: 1/mu = X (1 + y)/2 + Y/4, consistent with the reported X, Y and y
      CHECK(1.0 / role.mean_molecular_weight(T, rho) ==
            Approx(0.5 * role.hydrogen_fraction() * (1.0 + y) + 0.25 * role.helium_fraction()).epsilon(1e-14));
    }
  }
  CHECK(role.atomic_fraction(10.0, 1e-22 / rho_unit) == 0.0);             // cold: molecular
  CHECK(role.atomic_fraction(2e4, 1e-22 / rho_unit) == Approx(1.0).margin(1e-6));  // hot, thin: atomic
}
