// End-to-end validations of multigrid gravity (issue 5): momentum and angular momentum over 200
// steps of a rotating SPH collapse; direct -> multigrid in an example keeps its energy and momentum
// diagnostics in bounds; the multigrid force error against direct summation on a Maclaurin disk.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <vector>

#include "validation_support.hpp"

using namespace validation;

namespace {
using Stats = std::map<std::string, std::vector<double>>;

double sum_m_abs_v(const cloudfall::Particles& p) {
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) s += p.m[i] * std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  return s;
}

// Largest |X(step) - X(0)| over the run for the vector (cx, cy, cz) of stats.csv.
double max_vector_change(Stats& s, const char* cx, const char* cy, const char* cz) {
  double worst = 0;
  for (std::size_t k = 0; k < s[cx].size(); ++k)
    worst = std::max(worst, std::sqrt(std::pow(s[cx][k] - s[cx][0], 2) + std::pow(s[cy][k] - s[cy][0], 2) +
                                      std::pow(s[cz][k] - s[cz][0], 2)));
  return worst;
}

double max_relative_change(const std::vector<double>& v) {
  double worst = 0;
  for (double x : v) worst = std::max(worst, std::abs(x - v.front()) / std::abs(v.front()));
  return worst;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}
}  // namespace

TEST_CASE("200 steps of a rotating SPH collapse with multigrid gravity conserve momentum to 0.1% and angular "
          "momentum to 0.01%",
          "[validation][gravity][multigrid]") {
  const std::string dir = run_config("configs/tests/rotating_collapse_multigrid.yaml", "rotating_collapse_multigrid");
  auto s = read_stats(dir);
  REQUIRE(s["step"].size() == 201);
  // It is a collapse: the peak density rises well above the initial 0.24 (measured 9.2 at t = 3.57).
  CHECK(s["rho_max"].back() > 10 * s["rho_max"].front());
  const auto p0 = read_particles(dir + "/snapshot_0000.h5");
  const double mv = sum_m_abs_v(p0);  // the momentum scale; measured 0.70 (solid body, Omega 1.19)
  const double L0 = std::abs(s["lz"][0]);
  REQUIRE(mv > 0);
  REQUIRE(L0 > 0);
  const double dp = max_vector_change(s, "px", "py", "pz");
  const double dl = max_vector_change(s, "lx", "ly", "lz");
  INFO("sum m|v| = " << mv << ", L0 = " << L0 << "; max |dP| / sum m|v| = " << dp / mv << ", max |dL| / L0 = "
                     << dl / L0 << "; rho_max " << s["rho_max"].back() << " at t = " << s["time"].back());
  // The bounds (ML91's figures). SPH's pair forces are antisymmetric; the multigrid's
  // particle-grid-particle operator is symmetric (same B-spline both ways), so it has no self-force
  // and conserves momentum up to the boundary and rounding (plugin README: sum m a / sum m|a| <= 1e-7;
  // the bcc lattice's mirror symmetry keeps P at 3e-14 here): measured |dP| / sum m|v| = 4e-14.
  // The grid is not rotationally invariant, so torques do not cancel: measured max |dL| / L0 = 5.8e-5
  // (oscillating, not growing: the box is re-fitted each step), under the 1e-4 bound by a factor 1.7.
  // (A random sphere does worse: 1.2e-4 in 100 steps of the gravity-switch case below.)
  CHECK(dp / mv < 1e-3);
  CHECK(dl / L0 < 1e-4);
}

TEST_CASE("switching an example's gravity from direct to multigrid keeps its energy and momentum diagnostics in "
          "bounds",
          "[validation][gravity][multigrid]") {
  const std::string cfg = "configs/tests/gravity_switch.yaml";
  const std::string dir_mg = run_config(cfg, "gravity_switch_multigrid");
  const std::string dir_d =
      run_config(cfg, "gravity_switch_direct", "--set gravity.plugin=direct --set gravity.softening=0.02");
  auto mg = read_stats(dir_mg);
  auto d = read_stats(dir_d);
  REQUIRE(mg["step"].size() == 101);
  REQUIRE(d["step"].size() == 101);
  const double mv = sum_m_abs_v(read_particles(dir_mg + "/snapshot_0000.h5"));
  const double mv_end = sum_m_abs_v(read_particles(dir_mg + "/snapshot_0001.h5"));
  const double E0 = std::abs(d["e_tot"][0]);
  double dE_between = 0, dt_between = 0;
  for (std::size_t k = 0; k < d["e_tot"].size(); ++k) {
    dE_between = std::max(dE_between, std::abs(mg["e_tot"][k] - d["e_tot"][k]) / E0);
    dt_between = std::max(dt_between, std::abs(mg["time"][k] - d["time"][k]));
  }
  const double dE_d = max_relative_change(d["e_tot"]), dE_mg = max_relative_change(mg["e_tot"]);
  const double dp_d = max_vector_change(d, "px", "py", "pz"), dp_mg = max_vector_change(mg, "px", "py", "pz");
  const double L0 = std::abs(d["lz"][0]);
  const double dl_d = max_vector_change(d, "lx", "ly", "lz"), dl_mg = max_vector_change(mg, "lx", "ly", "lz");
  const double rho_d = d["rho_max"].back(), rho_mg = mg["rho_max"].back();
  INFO("t_end " << d["time"].back() << " / " << mg["time"].back() << "; max |dE/E0| direct " << dE_d
                << ", multigrid " << dE_mg << "; max |E_mg - E_direct| / |E0| " << dE_between << "; max |dP| / sum m|v| "
                << dp_d / mv << " / " << dp_mg / mv << " (sum m|v| " << mv << " -> " << mv_end
                << "); max |dL| / L0 " << dl_d / L0 << " / " << dl_mg / L0 << "; rho_max " << rho_d << " / "
                << rho_mg);
  // Same physics: the step is capped at 0.01 (the modules' limits are larger until t ~ 0.95), so
  // both runs take the same steps but the last few (measured time difference 2e-3 at step 100) and
  // collapse alike: rho_max at t = 1.0 is 3.44 (direct) and 3.57 (multigrid), 4% apart (the grid's
  // H = 0.066 -> 0.047 is wider than the softening 0.02). Bound 15%.
  CHECK(dt_between < 0.01);
  CHECK(rho_mg == Approx(rho_d).epsilon(0.15));
  // Energy: direct with a fixed softening is conservative (measured 1.3e-4, the SPH validation's
  // integrator error; bound 1e-3). The multigrid conserves momentum, not energy, and its cell width
  // (the close-pair softening) follows the contracting matter (plugin README: -1.5% in a cold collapse
  // to t = 0.9): measured 1.6e-3 here, the two e_tot curves 1.4e-3 of |E0| apart at most.
  // Bounds 1e-2 of |E0| = 0.54 (1.5% of e_kin = 0.37 at t = 1), a factor 6 over the measurements.
  CHECK(dE_d < 1e-3);
  CHECK(dE_mg < 1e-2);
  CHECK(dE_between < 1e-2);
  // Momentum: round-off with direct (2.6e-17), 3e-7 absolute (2.5e-6 of the initial sum m|v| = 0.12,
  // which grows to 0.86 by t = 1) with multigrid; the bound 1e-3.
  CHECK(dp_d / mv < 1e-12);
  CHECK(dp_mg / mv < 1e-3);
  // Angular momentum (L0 = 0.079): exact with direct (0 change); the grid's torques leave
  // 1.2e-4 after 100 steps of this random sphere -- a little above the 1e-4 the bcc sphere meets
  // over 200 steps in the test above (the random sphere's Poisson clumps on scale H feel the grid's
  // anisotropy more). Bound 5e-4: a factor 4 over the measurement, still 0.05%.
  CHECK(dl_d / L0 < 1e-10);
  CHECK(dl_mg / L0 < 5e-4);
}

namespace {
struct ForceComparison {
  double median = 0, p90 = 0, p99 = 0, max = 0;
  double radial_bias_a = 0, radial_bias_b = 0;   // median a_r / a_r(Maclaurin) - 1, 0.1 < r < 0.9
  double radial_p1_b = 0, radial_p99_b = 0;      // spread of b's a_r / a_r(Maclaurin) - 1
  double net_a = 0;                              // |sum m a| / sum m |a| of a
};

// a (multigrid) against b (direct), particle by particle (matched by id), and both against the
// analytic radial force of the Maclaurin disk, a_r = -Omega^2 r with Omega^2 = 3 pi G M / (4 R^3).
ForceComparison compare_forces(const cloudfall::Particles& a, const cloudfall::Particles& b) {
  std::map<std::int64_t, std::size_t> index;
  for (std::size_t j = 0; j < b.size(); ++j) index[b.id[j]] = j;
  std::vector<double> err, ra, rb;
  double sum_a = 0, sx = 0, sy = 0, sz = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto it = index.find(a.id[i]);
    REQUIRE(it != index.end());
    const std::size_t j = it->second;
    REQUIRE(a.x[i] == b.x[j]);
    const double ab = std::sqrt(b.ax[j] * b.ax[j] + b.ay[j] * b.ay[j] + b.az[j] * b.az[j]);
    err.push_back(std::sqrt(std::pow(a.ax[i] - b.ax[j], 2) + std::pow(a.ay[i] - b.ay[j], 2) +
                            std::pow(a.az[i] - b.az[j], 2)) / ab);
    const double r = std::hypot(a.x[i], a.y[i]);
    if (r > 0.1 && r < 0.9) {
      const double an = -0.75 * M_PI * r;
      ra.push_back((a.ax[i] * a.x[i] + a.ay[i] * a.y[i]) / r / an - 1);
      rb.push_back((b.ax[j] * b.x[j] + b.ay[j] * b.y[j]) / r / an - 1);
    }
    sum_a += a.m[i] * std::sqrt(a.ax[i] * a.ax[i] + a.ay[i] * a.ay[i] + a.az[i] * a.az[i]);
    sx += a.m[i] * a.ax[i], sy += a.m[i] * a.ay[i], sz += a.m[i] * a.az[i];
  }
  ForceComparison c;
  c.median = quantile(err, 0.5), c.p90 = quantile(err, 0.9), c.p99 = quantile(err, 0.99), c.max = quantile(err, 1.0);
  c.radial_bias_a = quantile(ra, 0.5), c.radial_bias_b = quantile(rb, 0.5);
  c.radial_p1_b = quantile(rb, 0.01), c.radial_p99_b = quantile(rb, 0.99);
  c.net_a = std::sqrt(sx * sx + sy * sy + sz * sz) / sum_a;
  return c;
}
}  // namespace

TEST_CASE("multigrid accelerations on a Maclaurin disk agree with direct summation: median and 99th-percentile "
          "relative error",
          "[validation][gravity][multigrid]") {
  // Gravity only, max_steps 0: snapshot_0000's Acceleration is the gravitational acceleration of the
  // initial 25,000-particle disk (the flattened state the collapse produces; ML91 sec. 10.1).
  const std::string cfg = "configs/tests/maclaurin_disk_forces.yaml";
  const std::string dir_mg = run_config(cfg, "maclaurin_disk_forces_multigrid");
  const double H = read_stats(dir_mg)["gravity.H"].front();  // the fine cell width: 0.0369
  const auto mg = read_particles(dir_mg + "/snapshot_0000.h5");
  REQUIRE(mg.size() > 20000);
  // Two references: direct summation with the softening eps = H (the resolution the grid has; its
  // kernel support 2 eps matches the B-spline's), and with a small softening 0.005 (the "true"
  // N-body force of the random particles, granular: mean spacing (pi/N)^(1/2) = 0.011).
  std::ostringstream set_h;
  set_h.precision(17);
  set_h << "--set gravity.plugin=direct --set gravity.softening=" << H;
  const auto dH = read_particles(run_config(cfg, "maclaurin_disk_forces_direct_H", set_h.str()) + "/snapshot_0000.h5");
  const auto d5 = read_particles(
      run_config(cfg, "maclaurin_disk_forces_direct_0.005", "--set gravity.plugin=direct --set gravity.softening=0.005") +
      "/snapshot_0000.h5");
  REQUIRE(dH.size() == mg.size());
  REQUIRE(d5.size() == mg.size());
  const auto cH = compare_forces(mg, dH);
  const auto c5 = compare_forces(mg, d5);
  INFO("N = " << mg.size() << ", H = " << H << ". |a_mg - a_direct| / |a_direct| with eps = H: median "
              << cH.median << ", p90 " << cH.p90 << ", p99 " << cH.p99 << ", max " << cH.max
              << "; with eps = 0.005: median " << c5.median << ", p90 " << c5.p90 << ", p99 " << c5.p99 << ", max "
              << c5.max << ". Median a_r / a_r(Maclaurin) - 1 (0.1 < r < 0.9): multigrid " << cH.radial_bias_a
              << ", direct eps = H " << cH.radial_bias_b << " (p1 " << cH.radial_p1_b << ", p99 " << cH.radial_p99_b
              << "), direct eps = 0.005 " << c5.radial_bias_b << " (p1 " << c5.radial_p1_b << ", p99 "
              << c5.radial_p99_b << "). |sum m a| / sum m|a| (multigrid) = " << cH.net_a);
  // (1) Against direct at the same resolution, measured: median 4.6e-2, p90 0.13, p99 0.43. The
  // difference is not the solver's (4th order; the plugin README's bcc sphere vs direct: median
  // 4.9e-4): it is how the two smoothings see the Poisson granularity of a random thin disk --
  // the force of the few particles within ~H, comparable to the smooth force at N = 25k in 2D, and
  // largest where the smooth force is small (the centre, a -> 0: the p99 tail). (README: random
  // sphere vs direct with eps = H, median 5.7e-2, p99 0.2; a disk is grainier.) Bounds 0.08 and 0.7.
  CHECK(cH.median < 0.08);
  CHECK(cH.p99 < 0.7);
  // (2) Against the small-softening direct sum the granular force dominates: the direct sum's own
  // a_r scatters by -350% .. +340% (p1 .. p99) around the analytic Maclaurin force, so this
  // comparison measures the disk's graininess, not the solver: measured median 0.61, p99 4.6. It
  // is reported, and bounded only loosely (median < 1: same force on typical particles to O(1)).
  CHECK(c5.median < 1.0);
  // (3) The smooth force: both against the analytic a_r = -(3 pi / 4) r of the continuous disk.
  // The grid sees the zero-thickness disk thickened to ~H: in-plane force low by O(H/R) (plugin
  // README: 1.3% at this budget); measured median -1.5% (direct eps = H: -3.1%, eps = 0.005:
  // -0.2%, the softening's own O(eps/R) bias). Bound 3%.
  CHECK(std::abs(cH.radial_bias_a) < 0.03);
  CHECK(std::abs(c5.radial_bias_b) < 0.01);
  // Momentum: the symmetric particle-grid-particle operator (README: disk 5e-9); measured 8e-8.
  CHECK(cH.net_a < 1e-6);
}
