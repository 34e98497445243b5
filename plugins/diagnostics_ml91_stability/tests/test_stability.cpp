// The ML91 sec. 7 numbers for the standard cloud (docs/physics/stability.md §6).
#include <catch2/catch.hpp>

#include <cloudfall/units.hpp>

#include "../src/stability.hpp"

using namespace cloudfall;

TEST_CASE("the standard cloud's stability parameters are the paper's", "[ml91]") {
  // M = 1e4 Msun, R = 12.6 pc, T = 70 K, v_e = 2.2 km/s, mu = 2.33, gamma = 1.4.
  const auto u = UnitSystem::from_mass_length(1.0e4 * constants::M_sun, 12.6 * constants::parsec);
  ml91::CloudState c;
  c.temperature = 70;
  c.mu = 2.33;
  c.omega = 2.2 * constants::km / u.velocity_cm_s;  // v_e / R with R = 1
  c.zeta_per_kelvin_per_mu = u.zeta_per_kelvin(1.0);
  const auto s = ml91::stability(c, 1.4);
  // docs/physics/stability.md §6 computed values to their printed digits (half a unit of the last digit).
  CHECK(s.zeta == Approx(0.0726).margin(0.00005));
  CHECK(s.alpha == Approx(0.3025).margin(0.00005));
  CHECK(s.beta == Approx(0.4725).margin(0.0005));   // 0.4725 is from the same constants
  CHECK(s.alpha_beta == Approx(0.1429).margin(0.0002));
  CHECK(s.mhn_region.find("non-fragmenting") != std::string::npos);
  CHECK(s.mc_sphere_g53 == Approx(0.734).margin(0.0005));  // the paper's "M/M_c = 0.74" (gamma 5/3)
  CHECK(s.mc_sphere == Approx(0.565).margin(0.0005));
  CHECK(s.mc_sphere_g1 == Approx(0.341).margin(0.0005));   // the paper's "M_c/M = 0.34"
  CHECK(s.mc_disk_g1 == Approx(0.0194).margin(0.00005));   // the paper's 0.02
  CHECK(s.lambda_c == Approx(1.16).margin(0.005));
  CHECK(s.toomre_q_centre == Approx(0.539).margin(0.0005));
  const double yr = u.time_s / constants::year;
  CHECK(s.t_ff * yr == Approx(7.41e6).epsilon(0.001));
  CHECK(s.rotation_period * yr == Approx(3.52e7).epsilon(0.002));
}

TEST_CASE("the MHN regions are split at 0.12 and 0.2", "[ml91]") {
  CHECK(ml91::mhn_region(0.047).find("fragmenting disk") != std::string::npos);
  CHECK(ml91::mhn_region(0.14).find("non-fragmenting") != std::string::npos);
  CHECK(ml91::mhn_region(0.21).find("equilibrium") != std::string::npos);
  // The three isothermal spheres of sec. 10.2 (v_e = 1.7 km/s; 65, 117, 184 K) land in the three regions.
  const auto u = UnitSystem::from_mass_length(1.0e4 * constants::M_sun, 12.6 * constants::parsec);
  ml91::CloudState c;
  c.mu = 2.33;
  c.omega = 1.7 * constants::km / u.velocity_cm_s;
  c.zeta_per_kelvin_per_mu = u.zeta_per_kelvin(1.0);
  // The paper prints alpha*beta = 0.047, 0.14, 0.21 for 65, 117, 184 K, but alpha is linear in T
  // and those values are not (0.14/0.047 = 3.0 against 117/65 = 1.8), so they cannot all follow
  // from eqs. 7.4-7.6; with gamma = 1.4 we get 0.079, 0.142, 0.224, which fall in the three MHN
  // regions the paper meant to sample (sec. 7). That is what is checked.
  const double T[3] = {65, 117, 184};
  const double ab[3] = {0.0794, 0.1429, 0.2248};
  const char* region[3] = {"region 3", "region 2", "region 1"};
  for (int k = 0; k < 3; ++k) {
    c.temperature = T[k];
    const auto s = ml91::stability(c, 1.4);
    CHECK(s.alpha_beta == Approx(ab[k]).epsilon(0.003));
    CHECK(s.mhn_region.rfind(region[k], 0) == 0);
  }
}
