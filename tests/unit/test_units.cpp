// Units: code units G = M = R = 1 (ML91 sec. 9) and the eq. 9.1 conversion coefficients.
#include <catch2/catch.hpp>

#include <cmath>

#include "cloudfall/units.hpp"

using namespace cloudfall;

namespace {
// ML91 eq. 9.1 with R* = R / 5 pc and M* = M / 1000 Msun.
struct Eq91 {
  double time, velocity, density, energy;
};
Eq91 eq91(double M_msun, double R_pc) {
  const double Rs = R_pc / 5.0, Ms = M_msun / 1000.0;
  return {1.658e14 * std::sqrt(Rs * Rs * Rs / Ms), 9.303e4 * std::sqrt(Ms / Rs), 0.544e-21 * Ms / (Rs * Rs * Rs),
          8.652e9 * Ms / Rs};
}
}  // namespace

TEST_CASE("eq. 9.1 coefficients are reproduced with the paper's solar mass", "[units]") {
  // ML91 computed eq. 9.1 with M_sun = 2.0e33 g; with that value our derivation from G, M and R
  // must agree to 0.5% (the tolerance; the paper prints 4 significant figures and is
  // internally consistent to 0.3%, docs/physics/initial_conditions.md §1).
  const auto u = UnitSystem::from_mass_length(1.0e4 * 2.0e33, 12.6 * constants::parsec);
  const auto e = eq91(1.0e4, 12.6);
  CHECK(u.time_s == Approx(e.time).epsilon(0.005));
  CHECK(u.velocity_cm_s == Approx(e.velocity).epsilon(0.005));
  CHECK(u.density_g_cm3 == Approx(e.density).epsilon(0.005));
  CHECK(u.specific_energy_erg_g == Approx(e.energy).epsilon(0.005));
}

TEST_CASE("with the modern solar mass the coefficients differ only by the mass ratio", "[units]") {
  // We use M_sun = 1.989e33 g. Each coefficient scales as a power of M (t ~ M^-1/2, v ~ M^1/2,
  // rho ~ M, e ~ M), so after removing that power the agreement is again 0.5%.
  const double M = 1.0e4 * constants::M_sun, R = 12.6 * constants::parsec;
  const auto u = UnitSystem::from_mass_length(M, R);
  const auto e = eq91(1.0e4, 12.6);
  const double r = constants::M_sun / 2.0e33;
  CHECK(u.time_s * std::sqrt(r) == Approx(e.time).epsilon(0.005));
  CHECK(u.velocity_cm_s / std::sqrt(r) == Approx(e.velocity).epsilon(0.005));
  CHECK(u.density_g_cm3 / r == Approx(e.density).epsilon(0.005));
  CHECK(u.specific_energy_erg_g / r == Approx(e.energy).epsilon(0.005));
  // docs/physics/initial_conditions.md §1 table, computed independently (M_sun = 1.989e33): 4 figures.
  CHECK(u.time_s == Approx(2.1041e14).epsilon(2e-4));
  CHECK(u.velocity_cm_s == Approx(1.8478e5).epsilon(2e-4));
  CHECK(u.density_g_cm3 == Approx(3.3842e-22).epsilon(2e-4));
  CHECK(u.specific_energy_erg_g == Approx(3.4143e10).epsilon(2e-4));
}

TEST_CASE("code units are self-consistent", "[units]") {
  const auto u = UnitSystem::from_mass_length(3.0e36, 5.0e19);
  // G in code units is 1: G M T^2 / R^3 = 1.
  CHECK(constants::G * u.mass_g * u.time_s * u.time_s / std::pow(u.length_cm, 3) == Approx(1.0).epsilon(1e-12));
  CHECK(u.velocity_cm_s * u.time_s == Approx(u.length_cm).epsilon(1e-12));
  CHECK(u.specific_energy_erg_g == Approx(u.velocity_cm_s * u.velocity_cm_s).epsilon(1e-12));
  CHECK(u.pressure_dyn_cm2 == Approx(u.density_g_cm3 * u.specific_energy_erg_g).epsilon(1e-12));
  // The free-fall time of the standard cloud: (pi^2/8)^1/2 tau = 7.41e6 yr (docs/physics/stability.md §6).
  const auto s = UnitSystem::from_mass_length(1.0e4 * constants::M_sun, 12.6 * constants::parsec);
  CHECK(std::sqrt(constants::pi * constants::pi / 8.0) * s.time_s / constants::year == Approx(7.41e6).epsilon(2e-3));
}
