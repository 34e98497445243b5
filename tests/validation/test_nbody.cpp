// Gravity-only validations of the host (issue 2): free fall against the analytic solution, and
// momentum conservation of the predictor-corrector with direct-sum forces.
#include <catch2/catch.hpp>

#include <cmath>

#include "validation_support.hpp"

using namespace validation;

namespace {
// Free fall of a uniform sphere (M = R = G = 1): every shell r0 -> r0 cos^2(b) at
// t = (b + sin b cos b) / sqrt(2). Solve for b by bisection.
double collapse_factor(double t) {
  double lo = 0, hi = M_PI / 2;
  for (int k = 0; k < 200; ++k) {
    double b = 0.5 * (lo + hi);
    (b + std::sin(b) * std::cos(b)) / std::sqrt(2.0) < t ? lo = b : hi = b;
  }
  double b = 0.5 * (lo + hi);
  return std::cos(b) * std::cos(b);
}
}  // namespace

TEST_CASE("a cold uniform sphere follows the analytic free-fall solution", "[validation][gravity]") {
  const std::string dir = run_config("configs/tests/freefall_validation.yaml", "freefall_validation");
  const std::vector<double> f = {0.25, 0.5, 0.75, 0.9};
  for (const auto& [snap, t_expect] : {std::pair{"snapshot_0005.h5", 0.5}, std::pair{"snapshot_0009.h5", 0.9}}) {
    double t = 0;
    auto p = read_particles(dir + "/" + snap, &t);
    REQUIRE(t == Approx(t_expect).margin(1e-9));
    auto r0 = std::vector<double>();
    for (double fr : f) r0.push_back(std::cbrt(fr));  // the initial Lagrangian radii of a uniform sphere
    auto r = lagrangian_radii(p, f);
    const double c = collapse_factor(t);
    for (std::size_t k = 0; k < f.size(); ++k) {
      // 2% (the bound). The bcc sphere of 4015 particles has a lattice discreteness in
      // M(<r) of about 3 (a/4) / r ~ 0.5-1% in radius at these mass fractions (a = 0.128), and
      // d ln r / d(t/t_ff) = -3 at t = 0.81 t_ff amplifies any error of the effective free-fall
      // time; softening 0.01 and dt = 0.005 contribute < 0.1%. Measured: at most 1.3%. A random
      // sphere at N = 8000 is 2.2% off at f = 0.25 (Poisson noise), hence the lattice.
      INFO("t = " << t << ", mass fraction " << f[k] << ": r = " << r[k] << ", analytic " << r0[k] * c);
      CHECK(r[k] == Approx(r0[k] * c).epsilon(0.02));
    }
  }
}

TEST_CASE("100 steps under direct gravity conserve momentum to round-off and angular momentum to 1e-6",
          "[validation][gravity]") {
  const std::string dir = run_config("configs/tests/rotating_conservation.yaml", "rotating_conservation");
  auto s = read_stats(dir);
  REQUIRE(s["step"].size() == 101);
  // The reference for momentum is sum m |v|. For solid-body rotation inside R = 1,
  // sum m |v| = Omega sum m r_cyl >= Omega sum m r_cyl^2 = L, so dividing by L is the stricter test.
  const double L0 = std::sqrt(std::pow(s["lx"][0], 2) + std::pow(s["ly"][0], 2) + std::pow(s["lz"][0], 2));
  REQUIRE(L0 > 0);
  const double scale = L0;
  double dp = 0, dl = 0;
  for (std::size_t k = 0; k < s["step"].size(); ++k) {
    dp = std::max(dp, std::sqrt(std::pow(s["px"][k] - s["px"][0], 2) + std::pow(s["py"][k] - s["py"][0], 2) +
                                std::pow(s["pz"][k] - s["pz"][0], 2)));
    dl = std::max(dl, std::sqrt(std::pow(s["lx"][k] - s["lx"][0], 2) + std::pow(s["ly"][k] - s["ly"][0], 2) +
                                std::pow(s["lz"][k] - s["lz"][0], 2)));
  }
  INFO("max |dp| = " << dp << ", max |dL| / L = " << dl / L0);
  // Pairwise-antisymmetric forces with the predictor-corrector conserve both exactly; round-off in
  // N^2 = 4e6 pair sums of magnitude ~1 per step leaves ~1e-14 per step.
  CHECK(dp / scale < 1e-12);
  CHECK(dl / L0 < 1e-6);
}
