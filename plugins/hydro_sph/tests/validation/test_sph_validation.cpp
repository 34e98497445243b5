// End-to-end validations of the `sph` module through the whole host (label "validation"):
// the Sod shock tube against the exact Riemann solution and the Sedov-Taylor blast wave against
// its self-similar radius. Each runs `cloudfall run configs/tests/<name>.yaml`.
#include <algorithm>
#include <cstdio>
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <vector>

#include "exact_riemann.hpp"
#include "validation_support.hpp"

using validation::ExactRiemann;
using validation::GasState;

namespace {
double relative_change(const std::vector<double>& e) { return std::abs(e.back() - e.front()) / std::abs(e.front()); }
}  // namespace

TEST_CASE("Sod shock tube matches the exact Riemann solution at t = 0.2", "[validation][sph]") {
  const std::string dir = validation::run_config("configs/tests/sod.yaml", "sod");
  double t = 0;
  const cloudfall::Particles p = validation::read_particles(dir + "/snapshot_0002.h5", &t);
  REQUIRE(t == Approx(0.2));
  const ExactRiemann exact(GasState{1.0, 0.0, 1.0}, GasState{0.125, 0.0, 0.1}, 1.4);
  // Toro (2009) table 4.2, test 1: p* = 0.30313, u* = 0.92745.
  CHECK(exact.p_star() == Approx(0.30313).epsilon(1e-4));
  CHECK(exact.u_star() == Approx(0.92745).epsilon(1e-4));

  // L1 errors per particle over |x| < 0.5 (each particle against the exact state at its own x).
  double l1_rho = 0, l1_v = 0, l1_P = 0, n = 0;
  double P_plateau = 0, v_plateau = 0, n_plateau = 0;
  double shock = -1;  // largest x where rho is still above the mid-value of the shock jump
  const double rho_mid = 0.5 * (0.26557 + 0.125);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.x[i];
    if (std::abs(x) >= 0.5) continue;
    const GasState e = exact.sample(x / t);
    l1_rho += std::abs(p.rho[i] - e.rho);
    l1_v += std::abs(p.vx[i] - e.u);
    l1_P += std::abs(p.P[i] - e.P);
    n += 1;
    if (x > 0.05 && x < 0.3) {  // between the rarefaction tail and the shock, away from the contact's 2h
      P_plateau += p.P[i];
      v_plateau += p.vx[i];
      n_plateau += 1;
    }
    if (x > 0.25 && p.rho[i] > rho_mid) shock = std::max(shock, x);
  }
  l1_rho /= n;
  l1_v /= n;
  l1_P /= n;
  P_plateau /= n_plateau;
  v_plateau /= n_plateau;
  const double shock_exact = 0.2 * 1.75216;  // shock speed of Toro's test 1
  INFO("L1 rho " << l1_rho << ", v " << l1_v << ", P " << l1_P << "; plateau P " << P_plateau << " v " << v_plateau
                 << "; shock at " << shock << " (exact " << shock_exact << ")");
  // Resolution limits (h = 0.045 on the left, 0.09 on the right): the shock and the contact are
  // smeared over ~2-3 h, which alone gives L1 ~ 0.02 in rho and P. Measured per particle: 0.023
  // (rho), 0.024 (P), 0.039 (v, largest in the smeared shock where v jumps by 0.93). Tolerances
  // 0.04, 0.04, 0.07.
  CHECK(l1_rho < 0.04);
  CHECK(l1_P < 0.04);
  CHECK(l1_v < 0.07);
  // The plateau between contact and shock (0.05 < x < 0.3): measured P -3.8%, v +2.7% (particle
  // noise behind the shock on the coarse right-hand lattice). Tolerance 7%.
  CHECK(P_plateau == Approx(exact.p_star()).epsilon(0.07));
  CHECK(v_plateau == Approx(exact.u_star()).epsilon(0.07));
  // Shock position: measured 0.011 behind; tolerance half a right-hand h, 0.045.
  CHECK(std::abs(shock - shock_exact) < 0.045);

  // Conservation over the run (stats.csv): total energy to 1e-3 (measured 7e-5; the predictor-
  // corrector's second-order time error), momentum to round-off in the periodic box.
  auto s = validation::read_stats(dir);
  CHECK(relative_change(s["e_tot"]) < 1e-3);
  const double p_scale = std::sqrt(2.0 * s["e_kin"].back() * 0.25 * 1.125);  // |p| ~ (2 E_kin M)^(1/2)
  for (const char* c : {"px", "py", "pz"}) CHECK(std::abs(s[c].back()) < 1e-12 * p_scale);
}

using validation::peak_radius;  // the densest shell in radial bins of 0.01

TEST_CASE("Sedov blast: the shock follows R = 1.1517 (E t^2 / rho)^(1/5)", "[validation][sph]") {
  const std::string dir = validation::run_config("configs/tests/sedov.yaml", "sedov");
  std::vector<double> times, radii;
  for (int k = 1; k <= 3; ++k) {
    double t = 0;
    char name[32];
    std::snprintf(name, sizeof name, "/snapshot_%04d.h5", k);
    const cloudfall::Particles p = validation::read_particles(dir + name, &t);
    const double R = 1.15167 * std::pow(t * t, 0.2);  // E = rho = 1, gamma = 5/3 (Sedov 1959)
    const double r = peak_radius(p);
    INFO("t " << t << ": densest shell at " << r << ", Sedov radius " << R);
    // The 5%. The densest shell (0.01-wide bins, ~70 particles each at r ~ 0.2) lies within
    // a bin of the self-similar radius: measured +1.4%, -2.4%, -2.9% at t = 0.01, 0.02, 0.03 (with
    // 0.02-wide bins the quantisation alone was +-5%). The peak trails the smoothed front by a
    // fraction of h (0.047), which is what is left of the error.
    CHECK(std::abs(r / R - 1.0) < 0.05);
    times.push_back(t);
    radii.push_back(r);
  }
  // Self-similar growth R ~ t^(2/5): exponent from t = 0.01 to 0.03 (measured 0.36; one 0.01 bin
  // at each end moves it by up to 0.07, hence 0.08).
  const double exponent = std::log(radii[2] / radii[0]) / std::log(times[2] / times[0]);
  INFO("growth exponent " << exponent);
  CHECK(std::abs(exponent - 0.4) < 0.08);
  // Total energy: measured 1.5e-3, almost all in the first few steps, when the time step cannot
  // yet see the explosion's velocities (mu = 0 at rest): tolerance 5e-3.
  auto s = validation::read_stats(dir);
  CHECK(relative_change(s["e_tot"]) < 5e-3);
}

TEST_CASE("adiabatic collapse of a rotating gas sphere conserves energy and angular momentum through bounce",
          "[validation][sph][gravity]") {
  const std::string dir = validation::run_config("configs/tests/adiabatic_collapse.yaml", "adiabatic_collapse");
  auto s = validation::read_stats(dir);
  const auto& e = s["e_tot"];
  const auto& th = s["e_therm"];
  REQUIRE(e.size() > 100);
  double worst = 0;
  for (double v : e) worst = std::max(worst, std::abs(v - e.front()) / std::abs(e.front()));
  const double th_max = *std::max_element(th.begin(), th.end());
  const double rho_max = *std::max_element(s["rho_max"].begin(), s["rho_max"].end());
  INFO("max |dE/E0| " << worst << "; e_therm max / initial " << th_max / th.front() << "; rho_max " << rho_max);
  // It really collapses and bounces: the thermal energy rises ~40-fold, the peak density ~100-fold
  // (the mean density is 3/4pi = 0.24); then the core re-expands (e_therm falls again).
  CHECK(th_max > 10 * th.front());
  CHECK(rho_max > 20.0);
  CHECK(th.back() < 0.7 * th_max);
  // Kinetic + thermal + potential: SPH's eq. 2.7 balances eq. 2.2 exactly, direct gravity with a
  // fixed softening is conservative, so what is left is the integrator's second-order error at
  // dt ~ 1.5e-3 near bounce: measured 8.6e-4 at worst (at maximum compression), 1e-4 at the end.
  // Tolerance 2e-3.
  CHECK(worst < 2e-3);
  // Central pair forces (hydro and gravity) and the predictor-corrector conserve angular momentum
  // (rounding only, ~1e-15 per step over ~300 steps) and linear momentum: 1e-10 of the angular
  // momentum (L = 0.079) and of the momentum scale (M |v|max ~ 1).
  const auto& lz = s["lz"];
  CHECK(std::abs(lz.back() - lz.front()) < 1e-10 * std::abs(lz.front()));
  for (const char* c : {"px", "py", "pz"}) CHECK(std::abs(s[c].back()) < 1e-10);
}
