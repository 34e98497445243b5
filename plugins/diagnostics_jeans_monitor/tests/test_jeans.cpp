// The Jeans mass of the monitor against the textbook value for the standard cloud.
#include <catch2/catch.hpp>

#include <cloudfall/units.hpp>

#include "../src/jeans.hpp"

using namespace cloudfall;

TEST_CASE("the Jeans mass of the standard cloud at 70 K", "[jeans]") {
  // rho = 3/(4 pi) (code), c^2 = zeta = 0.0726 (isothermal, mu = 2.33): in code units
  // M_J = pi^2.5 zeta^1.5 / (6 rho^0.5) = 17.493 * 0.019562 / (6 * 0.48860) = 0.11673; and the same in cgs.
  const auto u = UnitSystem::from_mass_length(1.0e4 * constants::M_sun, 12.6 * constants::parsec);
  const double rho = 3.0 / (4.0 * constants::pi);
  const double zeta = 70.0 * u.zeta_per_kelvin(2.33);
  const double mj_code = jeans::jeans_mass(rho * zeta, rho);
  const double rho_cgs = rho * u.density_g_cm3;
  const double c_cgs = std::sqrt(constants::R0 * 70.0 / 2.33);
  const double mj_cgs = std::pow(constants::pi, 2.5) * std::pow(c_cgs, 3) /
                        (6.0 * std::pow(constants::G, 1.5) * std::sqrt(rho_cgs));
  CHECK(mj_code * u.mass_g == Approx(mj_cgs).epsilon(1e-10));
  CHECK(mj_code == Approx(0.11673).epsilon(2e-4));
}

TEST_CASE("resolution ratio: below 1 when the neighbour mass exceeds M_J / factor", "[jeans]") {
  const double mj = jeans::jeans_mass(1.0, 1.0);
  CHECK(jeans::resolution_ratio(1.0, 1.0, mj / 100.0, 50.0, 2.0) == Approx(1.0));
  CHECK(jeans::resolution_ratio(1.0, 1.0, mj / 50.0, 50.0, 2.0) < 1.0);
  CHECK(jeans::jeans_mass(0.0, 1.0) == INFINITY);
}
