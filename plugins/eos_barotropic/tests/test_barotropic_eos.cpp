// The barotropic EOS (issue 13 item 2): P = c_s^2 rho [1 + (rho/rho_crit)^(gamma-1)].
#include <catch2/catch.hpp>
#include <cloudfall/state.hpp>
#include <cmath>
#include <vector>

#include "barotropic_eos.hpp"
#include "cloudfall_core/state_control.hpp"

using namespace cloudfall;
using cloudfall::plugins::BarotropicEos;

namespace {
UnitSystem cloud_units() { return UnitSystem::from_mass_length(1e4 * constants::M_sun, 12.6 * constants::parsec); }
constexpr double kRhoCrit = 1e-13;  // g/cm^3
}  // namespace

TEST_CASE("barotropic: isothermal below rho_crit, adiabatic above, twice the isothermal pressure at rho_crit",
          "[eos][barotropic]") {
  const UnitSystem u = cloud_units();
  const double rc = kRhoCrit / u.density_g_cm3;
  BarotropicEos eos(10.0, 2.33, rc, 1.4, 0.75, 0.25, u);
  // c_s^2 = k T / (mu m_H) by the cgs route, to code units: two routes to one product, 1e-13.
  const double c2 = constants::k_B * 10.0 / (2.33 * constants::m_H) / std::pow(u.velocity_cm_s, 2);
  CHECK(eos.isothermal_c2() == Approx(c2).epsilon(1e-13));
  State s;
  s.units = u;
  Particles& p = s.particles;
  const std::vector<double> rho = {1e-6 * rc, rc, 1e6 * rc};
  p.resize(rho.size());
  for (std::size_t i = 0; i < rho.size(); ++i) p.rho[i] = rho[i];
  eos.initialise(s);
  // Far below: isothermal to (1e-6)^0.4 = 4e-3 relative.
  CHECK(p.P[0] == Approx(c2 * rho[0]).epsilon(5e-3));
  CHECK(p.T[0] == Approx(10.0).epsilon(5e-3));
  // At rho_crit exactly twice (the bracket is 1 + 1).
  CHECK(p.P[1] == Approx(2 * c2 * rho[1]).epsilon(1e-14));
  CHECK(p.T[1] == Approx(20.0).epsilon(1e-14));
  CHECK(p.u[1] == Approx(1.5 * 2 * c2).epsilon(1e-14));
  // Far above: P ~ rho^gamma (the 1 in the bracket is 1e-6^0.4... of the power term: 4e-3).
  CHECK(p.P[2] == Approx(c2 * rho[2] * std::pow(1e6, 0.4)).epsilon(5e-3));
  CHECK_FALSE(eos.evolves_energy());
}

TEST_CASE("barotropic: the sound speed is dP/drho", "[eos][barotropic]") {
  const UnitSystem u = cloud_units();
  const double rc = kRhoCrit / u.density_g_cm3;
  BarotropicEos eos(10.0, 2.33, rc, 5.0 / 3.0, 0.75, 0.25, u);
  for (double x : {1e-3, 0.3, 1.0, 7.0, 1e4}) {
    const double r = x * rc, d = 1e-6 * r;
    auto P = [&](double q) { return eos.isothermal_c2() * q * eos.factor(q); };
    const double dPdrho = (P(r + d) - P(r - d)) / (2 * d);  // central difference: error ~ (1e-6)^2
    INFO("rho / rho_crit = " << x);
    CHECK(eos.sound_speed2(r) == Approx(dPdrho).epsilon(1e-8));
  }
}

TEST_CASE("barotropic: with individual time steps only the active gas is updated", "[eos][barotropic]") {
  const UnitSystem u = cloud_units();
  BarotropicEos eos(10.0, 2.33, kRhoCrit / u.density_g_cm3, 1.4, 0.75, 0.25, u);
  State s;
  s.units = u;
  Particles& p = s.particles;
  p.resize(4);
  for (std::size_t i = 0; i < 4; ++i) p.rho[i] = 1.0 + static_cast<double>(i), p.P[i] = -1.0;
  std::vector<std::uint32_t> index = {1, 3};
  std::vector<std::uint8_t> mask = {0, 1, 0, 1};
  ActiveSet a;
  a.individual = true;
  a.everyone = false;
  a.type[0].index = index.data();
  a.type[0].count = index.size();
  a.type[0].mask = mask.data();
  core::StateControl::set_active(s, a);
  eos.update(s);
  CHECK(p.P[0] == -1.0);
  CHECK(p.P[2] == -1.0);
  CHECK(p.P[1] > 0);
  CHECK(p.P[3] > 0);
}

TEST_CASE("barotropic: tabulate gives cgs values", "[eos][barotropic]") {
  const UnitSystem u = cloud_units();
  BarotropicEos eos(10.0, 2.33, kRhoCrit / u.density_g_cm3, 1.4, 0.75, 0.25, u);
  const Table t = eos.tabulate({{kRhoCrit}});
  REQUIRE(t.rows.size() == 1);
  const double c2 = constants::k_B * 10.0 / (2.33 * constants::m_H);  // cm^2/s^2
  CHECK(t.rows[0][1] == Approx(20.0).epsilon(1e-12));
  CHECK(t.rows[0][2] == Approx(2 * c2 * kRhoCrit).epsilon(1e-12));
}
