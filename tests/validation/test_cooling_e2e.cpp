// End-to-end energy bookkeeping with the molecular EOS and H2 + CO cooling (issue 4): adiabatic,
// e_tot is conserved; with cooling, e_tot + e_rad is, e_rad > 0 grows, and the gas cools to ~10 K
// within about one free-fall time (ML91 sec. 10).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "validation_support.hpp"

using namespace validation;

namespace {
// Index of the first row with time >= t.
std::size_t row_at(const std::vector<double>& time, double t) {
  return static_cast<std::size_t>(std::lower_bound(time.begin(), time.end(), t - 1e-9) - time.begin());
}
}  // namespace

// Both runs: 1989-particle bcc sphere, 70 K, v_equator 2.2 km/s, SPH global h, direct gravity with a
// fixed softening 0.02, dt capped at 0.005, 240 steps to t = 1.2 (t_ff = 1.11). The tolerances
// come from what SPH + direct achieves: the SPH adiabatic-collapse validation (configs/tests/
// adiabatic_collapse.yaml, a deep collapse and bounce at dt ~ 1.5e-3) conserves e_tot to 8.6e-4
// and is bounded at 2e-3; these runs are gentler (no bounce) and are bounded at 1e-3.

TEST_CASE("an adiabatic molecular-gas collapse conserves total energy", "[validation][cooling][eos]") {
  const std::string dir = run_config("configs/tests/molecular_collapse_adiabatic.yaml", "molecular_collapse_adiabatic");
  auto s = read_stats(dir);
  REQUIRE(s["step"].size() == 241);
  const auto& e = s["e_tot"];
  double worst = 0;
  for (double v : e) worst = std::max(worst, std::abs(v - e.front()) / std::abs(e.front()));
  INFO("E0 = " << e.front() << "; max |dE/E0| = " << worst << "; e_rad(end) = " << s["e_rad"].back()
               << "; rho_max " << s["rho_max"].front() << " -> " << s["rho_max"].back() << "; T " << s["t_min"].back()
               << " .. " << s["t_max"].back() << " K");
  // No cooling: nothing radiated.
  CHECK(s["e_rad"].back() == 0.0);
  // Molecular u(T) (rotation, vibration: gamma varies) is still an exact function of u, so SPH's
  // eq. 2.7 balances the pressure work of eq. 2.2 as for an ideal gas. Measured 9.1e-6 (a slow,
  // pressure-supported contraction: rho_max 0.24 -> 0.51). Bound 1e-3 (see above).
  CHECK(worst < 1e-3);
  // Angular momentum: central pair forces, as in the SPH validation (rounding only).
  CHECK(std::abs(s["lz"].back() - s["lz"].front()) < 1e-10 * std::abs(s["lz"].front()));

  // The same cloud started colder (20 K) and run to t = 1.6 (dt_max 0.01: 160 steps) is compressed
  // further: rho_max 0.24 -> 1.8, e_therm x 6.9, T_max 20 -> 186 K, through the range where H2's
  // rotational levels are excited (gamma leaves 5/3: the molecular EOS's own terms are exercised).
  const std::string dir2 = run_config("configs/tests/molecular_collapse_adiabatic.yaml", "molecular_collapse_adiabatic_20K",
                                      "--set initial_conditions.temperature=20 --set run.end_time=1.6 --set run.dt_max=0.01");
  auto s2 = read_stats(dir2);
  const auto& e2 = s2["e_tot"];
  double worst2 = 0;
  for (double v : e2) worst2 = std::max(worst2, std::abs(v - e2.front()) / std::abs(e2.front()));
  const double rho2 = *std::max_element(s2["rho_max"].begin(), s2["rho_max"].end());
  const double T2 = *std::max_element(s2["t_max"].begin(), s2["t_max"].end());
  INFO("20 K start: " << s2["step"].back() << " steps; max |dE/E0| = " << worst2 << "; rho_max peak " << rho2
                      << "; T_max peak " << T2 << " K");
  CHECK(rho2 > 1.5);
  CHECK(T2 > 100.0);
  // Measured 1.4e-4 (the integrator's second-order error at dt = 0.01, largest in the fastest
  // compression, t ~ 1.4). Bound 1e-3.
  CHECK(worst2 < 1e-3);
  CHECK(std::abs(s2["lz"].back() - s2["lz"].front()) < 1e-10 * std::abs(s2["lz"].front()));
}

TEST_CASE("with H2 + CO cooling e_rad grows, e_tot + e_rad is conserved and the gas cools to ~10 K in a free-fall "
          "time",
          "[validation][cooling][eos]") {
  const std::string dir = run_config("configs/tests/molecular_collapse_cooling.yaml", "molecular_collapse_cooling");
  auto s = read_stats(dir);
  REQUIRE(s["step"].size() == 241);
  const auto& e = s["e_tot"];
  const auto& er = s["e_rad"];
  const double E0 = std::abs(e.front());
  // stats.csv's energies and e_rad are those of the step's midpoint state (the integrator's
  // diagnostic view: midpoint positions, mean velocity, u = (u0 + u1)/2, and e_rad before the step
  // plus half of what the step radiated), so the columns of one row add up directly.
  double worst_raw = 0;
  bool grows = true;
  for (std::size_t k = 1; k < e.size(); ++k) {
    worst_raw = std::max(worst_raw, std::abs(e[k] + er[k] - e.front()) / E0);
    grows = grows && er[k] > er[k - 1];
  }
  const std::size_t k11 = row_at(s["time"], 1.1);
  REQUIRE(k11 < e.size());
  const double t_min_11 = s["t_min"][k11];
  std::size_t k_below12 = 0;
  while (k_below12 < e.size() && s["t_min"][k_below12] > 12.0) ++k_below12;
  INFO("E0 = " << e.front() << "; e_rad(end) = " << er.back() << " (" << er.back() / E0
               << " |E0|); max |E + E_rad - E0| / |E0| = " << worst_raw << "; t_min(t = " << s["time"][k11]
               << ") = " << t_min_11 << " K, t_max " << s["t_max"][k11] << " K; t_min < 12 K from t = "
               << (k_below12 < e.size() ? s["time"][k_below12] : -1.0) << "; rho_max(end) " << s["rho_max"].back());
  // Radiation removes energy and never returns it (no cosmic-ray heating): e_rad > 0, rising every
  // step. Measured e_rad(1.2) = 0.189 = 1.4 |E0| (the initial thermal energy was 0.18).
  CHECK(er.back() > 0);
  CHECK(grows);
  CHECK(er.back() > 0.5 * E0);
  // Conservation of e_tot + e_rad: the implicit solve's energy is accounted exactly
  // (sum m (u_start + dt Q - u)), so what is left is the SPH + direct integrator error, as
  // adiabatic. Measured 1.5e-5 (largest at the end, where the core starts to collapse). Bound 1e-3.
  CHECK(worst_raw < 1e-3);
  // ML91 sec. 10: "the gas is typically cooled to 10 K in one free-fall time". Measured: t_min
  // falls below 12 K by t = 0.5 and reaches the solver's T_cutoff (5 K, below which Lambda = 0) by
  // t ~ 0.9; at t = 1.1 (~ t_ff) it is 5.0 K. Bound: at most 12 K, and not below the 5 K cut-off
  // (minus the implicit solve's tolerance).
  CHECK(t_min_11 <= 12.0);
  CHECK(t_min_11 >= 4.9);
  CHECK(s["time"][k_below12] < 1.11);
}

TEST_CASE("stats.csv: e_tot + e_rad of the same row is conserved with cooling (README)", "[validation][cooling]") {
  // README: "e_rad is the energy radiated so far, so e_tot + e_rad is conserved", row by row. The
  // energies of a row belong to the step's midpoint, so its e_rad is the radiated energy before the
  // step plus half of the step's (DiagnosticView::step_fraction = 0.5). The first 20 steps, where
  // cooling is fastest (t_cool = 0.07 tau at 70 K): pairing e_tot with the end-of-step e_rad was off
  // by 4e-2 of |E0| after the first step. Bound: the 1e-3 of the test above.
  const std::string dir = run_config("configs/tests/molecular_collapse_cooling.yaml", "molecular_collapse_cooling_raw",
                                     "--set run.max_steps=20");
  auto s = read_stats(dir);
  const auto& e = s["e_tot"];
  const auto& er = s["e_rad"];
  double worst_raw = 0;
  for (std::size_t k = 0; k < e.size(); ++k) worst_raw = std::max(worst_raw, std::abs(e[k] + er[k] - e.front()) / std::abs(e.front()));
  INFO("max |e_tot + e_rad - E0| / |E0| over the rows = " << worst_raw);
  CHECK(worst_raw < 1e-3);
}
