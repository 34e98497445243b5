// Short versions of two of the paper's runs (issue 6): ML91 sec. 10.1's Maclaurin disk, cooling
// against isothermal, at reduced N and time; asserts the direction of the result: the cooling disk
// collapses faster (ML91: cooling removes the pressure support, the isothermal disk stays at 70 K).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "validation_support.hpp"

using namespace validation;

namespace {
// First time rho_max >= rho, interpolated in log rho between rows (share/scripts/cf_rho_max.py
// time_to_reach); infinity if never reached.
double time_to_reach(const std::vector<double>& t, const std::vector<double>& r, double rho) {
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (r[k] < rho) continue;
    if (k == 0) return t[0];
    const double f = (std::log(rho) - std::log(r[k - 1])) / (std::log(r[k]) - std::log(r[k - 1]));
    return t[k - 1] + f * (t[k] - t[k - 1]);
  }
  return std::numeric_limits<double>::infinity();
}
}  // namespace

TEST_CASE("ML91 Maclaurin disk, short run: the cooling disk collapses faster than the isothermal one",
          "[validation][paper]") {
  // The paper's 4,000-particle configs, unchanged but for N = 2000, t_end = 1.0 tau = 0.9 t_ff (the
  // paper runs 0.8 and 2.4) and no snapshots but the first and last: both disks start identical
  // (same seed, 70 K, equilibrium rotation). Measured: 142 steps (cooling) and 91 (isothermal),
  // ~20 s for both on the loaded 2-core machine.
  const std::string extra =
      "--set run.end_time=1.0 --set initial_conditions.particles=2000 --set output.snapshot_interval=0";
  const std::string dir_c = run_config("configs/paper/maclaurin_cooling_4k.yaml", "paper_short_maclaurin_cooling", extra);
  const std::string dir_i =
      run_config("configs/paper/maclaurin_isothermal_4k.yaml", "paper_short_maclaurin_isothermal", extra);
  auto c = read_stats(dir_c);
  auto i = read_stats(dir_i);
  REQUIRE(c["time"].back() == Approx(1.0).margin(1e-9));
  REQUIRE(i["time"].back() == Approx(1.0).margin(1e-9));
  REQUIRE(c["rho_max"].front() == Approx(i["rho_max"].front()).epsilon(1e-12));  // the same initial disk
  const double rc = c["rho_max"].back(), ri = i["rho_max"].back();
  const double rho_thr = 30.0;  // 3.7 x the initial central 8.0
  const double tc = time_to_reach(c["time"], c["rho_max"], rho_thr), ti = time_to_reach(i["time"], i["rho_max"], rho_thr);
  INFO("steps " << c["step"].back() << " (cooling), " << i["step"].back() << " (isothermal); rho_max(0) "
                << c["rho_max"].front() << "; rho_max(1.0): cooling " << rc << ", isothermal " << ri << " (ratio "
                << rc / ri << "); t_min(1.0) cooling " << c["t_min"].back() << " K; time to rho_max = " << rho_thr
                << ": cooling " << tc << ", isothermal " << ti << " (ratio " << tc / ti << ")");
  // The cooling disk really cools (ML91: to ~10 K; 1.6 K here at t = 1.0 in the 2000-particle
  // disk's densest gas); the isothermal one stays at 70 K.
  CHECK(c["t_min"].back() < 20.0);
  CHECK(i["t_min"].back() == Approx(70.0).epsilon(1e-6));
  // Direction of the result, with a margin. rho_max cooling / isothermal, measured: 1.04 (t = 0.1),
  // 1.11 (0.2), 1.13 (0.3), 1.16 (0.4), 1.38 (0.5), 1.82 (0.6), 2.14 (0.7), 2.9 (0.8), 3.4 (0.9),
  // 5.6 (1.0): it grows steadily (not noise at one step). Bounds: ahead at every quarter of the run,
  // and at the end by a factor 2 (the measured factor at t = 0.7).
  for (double t : {0.25, 0.5, 0.75}) {
    const auto kc = static_cast<std::size_t>(std::lower_bound(c["time"].begin(), c["time"].end(), t) - c["time"].begin());
    const auto ki = static_cast<std::size_t>(std::lower_bound(i["time"].begin(), i["time"].end(), t) - i["time"].begin());
    INFO("t = " << t << ": rho_max cooling " << c["rho_max"][kc] << " (t = " << c["time"][kc] << "), isothermal "
                << i["rho_max"][ki] << " (t = " << i["time"][ki] << ")");
    CHECK(c["rho_max"][kc] > i["rho_max"][ki]);
  }
  CHECK(rc > 2.0 * ri);
  // Time to rho_max = 30, which the isothermal disk reaches near the end of the run: measured
  // t_cool = 0.62, t_iso = 0.88 (ratio 0.71). Bound 0.85.
  CHECK(tc < 0.85 * ti);
}
