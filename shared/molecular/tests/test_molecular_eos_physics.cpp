// Tests of the ML91 sec. 3 thermodynamics against docs/physics/molecular_eos.md (§§3-7 and the §10 anchors).
// Tolerances: an anchor quoted to d significant digits is checked to half a unit of its last
// digit (plus 1e-12 for round-off), so each fails if the printed value does not round to ours.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "molecular_constants.hpp"
#include "molecular_eos_physics.hpp"

using namespace cloudfall::molecular;
namespace c = cloudfall::molecular::constants;

namespace {

const MolecularGasParams gas{};

// n_tot = rho X / m_H  ->  rho (docs/physics/molecular_eos.md §2)
double rho_of_n(double n_tot) { return n_tot * c::m_hydrogen / gas.X; }

// gamma_cv = 1 + (R0/mu)/(du/dT)_rho at fixed mu (docs/physics/molecular_eos.md §7)
double gamma_cv(double T, double rho) {
  const double mu = mean_molecular_weight(dissociation_fraction(T, rho, gas), gas);
  return 1.0 + c::gas_constant / mu / du_dT(T, rho, gas);
}

// |value - quoted| <= half a unit in the last quoted significant digit
bool rounds_to(double value, double quoted, int significant_digits) {
  if (quoted == 0.0) return value == 0.0;
  const double unit = std::pow(10.0, std::floor(std::log10(std::abs(quoted))) - (significant_digits - 1));
  return std::abs(value - quoted) <= 0.5 * unit * (1.0 + 1e-9) + 1e-300;
}

// |value - quoted| <= half a unit in the quoted decimal place (for fractions printed as 0.000)
bool rounds_to_decimals(double value, double quoted, int decimals) {
  return std::abs(value - quoted) <= 0.5 * std::pow(10.0, -decimals) * (1.0 + 1e-9);
}

}  // namespace

TEST_CASE("molecular_eos.md §10 anchors of the EOS", "[eos][anchor]") {
  const double rho = 1e-22;  // y = 0 below ~500 K at any cloud density
  CHECK(rounds_to(u_of_T(70.0, rho, gas), 6.1378e9, 5));
  CHECK(rounds_to(gamma_u(70.0, rho, gas), 1.4116, 5));
  CHECK(rounds_to(f_tot(70.0), 75.9, 3));
  CHECK(rounds_to(ortho_fraction_equilibrium(70.0), 0.439, 3));
  CHECK(rounds_to(f_tot(1000.0), 971.4, 4));
  CHECK(rounds_to(dissociation_fraction(1000.0, rho_of_n(100.0), gas), 0.359, 3));
}

TEST_CASE("molecular_eos.md §7 table: u, mu, gamma_u, gamma_cv, f_tot, ortho fraction", "[eos]") {
  struct Row { double T, n, u, mu, g_u, g_cv, f, ortho; };
  // f_tot printed as 2e-12 and 6e-5 (1 digit) at 5 and 10 K; the 1000/3000 K rows at n_tot=100
  const std::vector<Row> rows = {
      {5, 36.21, 2.71e8, 2.2857, 1.6667, 1.6667, 2e-12, 0.000},
      {10, 36.21, 5.41e8, 2.2857, 1.6667, 1.6666, 6e-5, 0.000},
      {20, 36.21, 1.09e9, 2.2857, 1.6610, 1.6213, 0.30, 0.002},
      {50, 36.21, 3.91e9, 2.2857, 1.4610, 1.3057, 39.0, 0.228},
      {70, 36.21, 6.14e9, 2.2857, 1.4116, 1.3549, 75.9, 0.439},
      {100, 36.21, 8.84e9, 2.2857, 1.4084, 1.4427, 111, 0.613},
      {200, 36.21, 1.65e10, 2.2857, 1.4369, 1.4591, 184, 0.740},
      {500, 36.21, 4.16e10, 2.2857, 1.4333, 1.4241, 471, 0.750},
      {1000, 100, 6.68e11, 1.7474, 1.0707, 1.0039, 971, 0.750},
      {3000, 100, 1.91e12, 1.2308, 1.1053, 1.6667, 2971, 0.750},
  };
  for (const auto& r : rows) {
    INFO("T = " << r.T << " K, n_tot = " << r.n);
    const double rho = rho_of_n(r.n);
    const double y = dissociation_fraction(r.T, rho, gas);
    CHECK(rounds_to(u_of_T(r.T, rho, gas), r.u, 3));
    CHECK(rounds_to(mean_molecular_weight(y, gas), r.mu, 5));
    CHECK(rounds_to(gamma_u(r.T, rho, gas), r.g_u, 5));
    CHECK(rounds_to(gamma_cv(r.T, rho), r.g_cv, 5));
    CHECK(rounds_to(f_tot(r.T), r.f, r.T <= 10 ? 1 : (r.T < 50 ? 2 : 3)));
    CHECK(rounds_to_decimals(ortho_fraction_equilibrium(r.T), r.ortho, 3));
  }
}

TEST_CASE("molecular_eos.md §7: mu and gamma_u at 1000 K for n_tot = 1 ... 1e4", "[eos]") {
  const std::vector<std::vector<double>> rows = {
      {1, 1.257, 1.040}, {10, 1.403, 1.046}, {100, 1.747, 1.071}, {1e3, 2.053, 1.134}, {1e4, 2.203, 1.240}};
  // This list is given to 3 decimals but not always rounded (mu = 1.40354 at n = 10 is printed
  // 1.403), so it is checked to one unit of the last decimal.
  for (const auto& r : rows) {
    INFO("n_tot = " << r[0]);
    const double rho = rho_of_n(r[0]);
    CHECK(mean_molecular_weight(dissociation_fraction(1000.0, rho, gas), gas) == Approx(r[1]).margin(1e-3));
    CHECK(gamma_u(1000.0, rho, gas) == Approx(r[2]).margin(1e-3));
  }
}

TEST_CASE("5 K < T < 20 K: u is translational only, to 1%", "[eos]") {
  // Rotation is frozen out: u -> R0 T (3/8 Y + 3/4 X) (He + H2 translation). At 20 K the
  // rotational share is 0.86%, so 1% (the bound) is tight but passes.
  double worst = 0.0;
  for (double T = 5.0; T <= 20.0; T += 0.25) {
    const double translational = c::gas_constant * T * (0.375 * gas.Y + 0.75 * gas.X);
    worst = std::max(worst, std::abs(u_of_T(T, 1e-22, gas) / translational - 1.0));
  }
  CHECK(worst < 0.01);
  CHECK(worst > 0.0);
}

TEST_CASE("300-500 K: rotational energy within 1% of k (T - theta_rot/3)", "[eos]") {
  // High-T limit of the rigid rotor, f = T - theta/3 - theta^2/(45 T) + ...; the correction is
  // < 0.2% at 300 K, so 1% fails on any real error in the sums or the spin weights.
  for (double T = 300.0; T <= 500.0; T += 10.0) {
    INFO("T = " << T);
    CHECK(f_tot(T) == Approx(T - c::theta_rot / 3.0).epsilon(0.01));
  }
  // ... and for the frozen 3:1 mixture the ortho zero point 2 theta_rot is removed (0.75 of it)
  CHECK(f_tot(2000.0, OrthoPara::frozen_3to1) ==
        Approx(f_tot(2000.0) - 1.5 * c::theta_rot).epsilon(1e-4));
}

TEST_CASE("y -> 1 above a few thousand K at the paper's densities", "[eos]") {
  // Densities from the initial cloud (8e-23) to 1e4 times that; LTE dissociation (eq. 3.4).
  for (double rho : {1e-24, 8.077e-23, 1e-20, 1e-18}) {
    for (double T : {3000.0, 5000.0, 1e4}) {
      INFO("rho = " << rho << ", T = " << T);
      CHECK(dissociation_fraction(T, rho, gas) > 0.999);
    }
    CHECK(dissociation_fraction(300.0, rho, gas) < 1e-20);
  }
  // docs/physics/molecular_eos.md §3: y = 1/2 at T_half = 52490 / ln(4.22/(rho X)) (921 K at 1e-24 ... 1361 K at 1e-16)
  for (double rho : {1e-24, 1e-22, 1e-18, 1e-16}) {
    const double T_half = c::saha_temperature / std::log(2.0 * c::saha_density / (rho * gas.X));
    CHECK(dissociation_fraction(T_half, rho, gas) == Approx(0.5).epsilon(1e-12));
  }
  // underflow guard: no NaN at extreme inputs
  CHECK(dissociation_fraction(0.5, 1e-30, gas) == 0.0);
  CHECK(dissociation_fraction(1e6, 1e-30, gas) == Approx(1.0));
  CHECK(dissociation_fraction(-1.0, 1e-22, gas) == 0.0);
}

TEST_CASE("u increases monotonically in T at fixed rho", "[eos]") {
  // docs/physics/molecular_eos.md §5: checked from 1 K to 2e4 K for rho in 1e-24 ... 1e-14
  for (double lr = -25.0; lr <= -14.0; lr += 0.5) {
    const double rho = std::pow(10.0, lr);
    double previous = 0.0;
    bool monotone = true;
    for (double lT = 0.0; lT <= std::log10(2e4); lT += 1e-3) {
      const double u = u_of_T(std::pow(10.0, lT), rho, gas);
      monotone = monotone && u > previous;
      previous = u;
    }
    INFO("rho = " << rho);
    CHECK(monotone);
  }
}

TEST_CASE("P and mu are consistent (eqs. 3.11-3.12)", "[eos]") {
  CHECK(mean_molecular_weight(0.0, gas) == Approx(1.0 / 0.4375).epsilon(1e-14));   // 2.2857
  CHECK(mean_molecular_weight(1.0, gas) == Approx(1.0 / 0.8125).epsilon(1e-14));   // 1.2308
  for (double rho : {1e-24, 1e-20, 1e-16}) {
    for (double T : {10.0, 70.0, 900.0, 1200.0, 3000.0}) {
      const double y = dissociation_fraction(T, rho, gas);
      const double P = pressure(T, rho, gas);
      CHECK(P == Approx(rho * c::gas_constant * T / mean_molecular_weight(y, gas)).epsilon(1e-14));
      CHECK(P == Approx((gamma_u(T, rho, gas) - 1.0) * rho * u_of_T(T, rho, gas)).epsilon(1e-12));
      const double mu = mean_molecular_weight(y, gas);
      CHECK(mu <= 1.0 / 0.4375 + 1e-12);
      CHECK(mu >= 1.0 / 0.8125 - 1e-12);
    }
  }
}

TEST_CASE("analytic heat capacities agree with finite differences", "[eos]") {
  // central differences in T with h = 1e-4 T: truncation ~ h^2 u'''/6 ~ 1e-8 relative
  for (auto mode : {OrthoPara::equilibrium, OrthoPara::frozen_3to1}) {
    MolecularGasParams g = gas;
    g.ortho_para = mode;
    for (double T : {8.0, 30.0, 50.0, 70.0, 300.0, 2000.0, 8000.0}) {
      const double h = 1e-4 * T;
      const double fd = (energy_h2(T + h, mode) - energy_h2(T - h, mode)) / (2 * h);
      CHECK(energy_h2_dT(T, mode) == Approx(fd).epsilon(1e-6));
      for (double rho : {1e-22, 1e-16}) {
        const double fdu = (u_of_T(T + h, rho, g) - u_of_T(T - h, rho, g)) / (2 * h);
        CHECK(du_dT(T, rho, g) == Approx(fdu).epsilon(1e-6));
      }
    }
  }
}

TEST_CASE("frozen 3:1 ortho/para switch (molecular_eos.md §4)", "[eos]") {
  MolecularGasParams frozen = gas;
  frozen.ortho_para = OrthoPara::frozen_3to1;
  // both start from zero energy and agree with each other where rotation is frozen out
  CHECK(u_of_T(8.0, 1e-22, frozen) == Approx(u_of_T(8.0, 1e-22, gas)).epsilon(1e-4));
  // at 70 K the frozen mixture has far less rotational energy above its ground states
  CHECK(f_tot(70.0, OrthoPara::frozen_3to1) < 1.0);
  CHECK(adiabatic_index(70.0, 1e-22, frozen) > adiabatic_index(70.0, 1e-22, gas));
}
