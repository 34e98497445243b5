// A static parcel at the standard cloud density cooling from 70 K: repeated implicit updates
// (TR-BDF2 sub-steps by default, eq.-5.1 backward Euler as the paper mode) against an
// independent, high-accuracy integration of du/dt = -Lambda/rho. The validation: 1% in T at 0.1, 0.3, 0.5 tau with large steps
// (10 t_cool) and small ones, at most 8 evaluations of f per solve on average.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <vector>

#include "cooling_test_support.hpp"
#include "h2_co_constants.hpp"
#include "h2_co_cooling_table.hpp"
#include "implicit_energy.hpp"
#include "molecular_table.hpp"

using namespace cloudfall::cooling;
namespace mol = cloudfall::molecular;

namespace {

constexpr double rho = 8.077e-23;             // g/cm^3, M = 1e4 Msun in R = 12.6 pc
const double n_tot = cooling_test::rho_of_n(1.0) > 0 ? rho / cooling_test::rho_of_n(1.0) : 0;
const double tau = 6.67e6 * constants::year;  // code time unit (R^3/GM)^1/2 (docs/physics/initial_conditions.md §1)
constexpr std::array<double, 3> sample_times = {0.1, 0.3, 0.5};  // in tau
constexpr double T_start = 70.0;

// Reference: classical RK4 on dT/dt = -Lambda(n, T, y)/(rho du/dT), direct formulas only (no
// tables, no implicit solver), `steps` equal steps to 0.5 tau.
std::array<double, 3> reference(int steps) {
  const CoolingOptions o;
  auto rhs = [&](double T) {
    const double y = mol::dissociation_fraction(T, rho, cooling_test::gas);
    return -cooling_rates(n_tot, T, y, o).total / (rho * mol::du_dT(T, rho, cooling_test::gas));
  };
  const double h = 0.5 * tau / steps;
  std::array<double, 3> out{};
  double T = T_start;
  std::size_t next = 0;
  for (int i = 1; i <= steps; ++i) {
    const double k1 = rhs(T), k2 = rhs(T + 0.5 * h * k1), k3 = rhs(T + 0.5 * h * k2),
                 k4 = rhs(T + h * k3);
    T += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    if (next < out.size() && std::abs(i * h - sample_times[next] * tau) < 0.5 * h) out[next++] = T;
  }
  return out;
}

const std::array<double, 3>& converged_reference() {
  static const std::array<double, 3> ref = reference(200000);
  return ref;
}

struct ImplicitRun {
  std::array<double, 3> T{};
  double mean_evaluations = 0.0;  // per implicit (eq.-5.1-form) solve
  int max_evaluations = 0;        // in one solve
  double mean_substeps = 0.0;     // sub-steps per step (per particle update)
  int max_substeps = 0;
  long steps = 0, substeps = 0, solves = 0, evaluations = 0, fallbacks = 0;
  double T_min = 1e300, T_max_increase = 0.0;  // lowest T seen; largest rise of T in one step
};

const mol::MolecularTable& eos_table() {
  static const mol::MolecularTable eos(cooling_test::gas, {});
  return eos;
}

const CoolingTable& default_cooling() {
  static const CoolingTable cooling(CoolingOptions{}, {});
  return cooling;
}

// Repeated implicit updates with step dt (the last step before each sample time is shortened),
// each through integrate_energy (sub-cycled per `sub`; substep_cooling_times = 0: one sub-step).
ImplicitRun implicit_run(double dt, const ImplicitEnergyOptions& o, const SubcyclingOptions& sub,
                         const CoolingTable& cooling = default_cooling(), double T_initial = T_start,
                         const std::array<double, 3>& samples = sample_times) {
  const mol::MolecularTable& eos = eos_table();
  ImplicitRun run;
  double T = T_initial, t = 0.0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double t_end = samples[k] * tau;
    while (t < t_end * (1.0 - 1e-12)) {
      const double h = std::min(dt, t_end - t);
      ImplicitEnergyStep p;
      p.T0 = T;
      p.u_start = eos.u(T, rho);
      p.heating = 0.0;  // Q = 0: static parcel
      p.dt = h;
      p.rho = rho;
      p.n = n_tot;
      const auto r = integrate_energy(
          p, [&](double T1) { return eos.u(T1, rho); },
          [&](double n, double T1) {
            return cooling.rates(n, T1, mol::dissociation_fraction(T1, rho, cooling_test::gas)).total;
          },
          o, sub);
      REQUIRE(r.status == ImplicitEnergyStatus::converged);
      REQUIRE(r.u1 > 0.0);
      run.T_max_increase = std::max(run.T_max_increase, r.T1 - T);
      T = r.T1;
      run.T_min = std::min(run.T_min, T);
      t += h;
      ++run.steps;
      run.substeps += r.substeps;
      run.solves += r.solves;
      run.fallbacks += r.fallbacks;
      run.evaluations += r.evaluations;
      run.max_evaluations = std::max(run.max_evaluations, r.max_evaluations);
      run.max_substeps = std::max(run.max_substeps, r.substeps);
    }
    run.T[k] = T;
  }
  run.mean_evaluations = static_cast<double>(run.evaluations) / static_cast<double>(run.solves);
  run.mean_substeps = static_cast<double>(run.substeps) / static_cast<double>(run.steps);
  return run;
}

double initial_cooling_time() {
  return rho * mol::u_of_T(T_start, rho, cooling_test::gas) / cooling_test::lambda(n_tot, T_start);
}

ImplicitEnergyOptions paper_rule() {
  ImplicitEnergyOptions o;
  o.stop_rule = ImplicitStopRule::paper;
  return o;
}

// the paper's scheme: one eq.-5.1 (backward-Euler) solve per step
SubcyclingOptions no_subcycling() {
  SubcyclingOptions s;
  s.scheme = CoolingScheme::backward_euler;
  s.substep_cooling_times = 0.0;
  return s;
}

SubcyclingOptions subcycling(double substep_cooling_times, CoolingScheme scheme = CoolingScheme::tr_bdf2) {
  SubcyclingOptions s;
  s.scheme = scheme;
  s.substep_cooling_times = substep_cooling_times;
  return s;
}

std::array<double, 3> relative_errors(const ImplicitRun& run, const std::array<double, 3>& ref) {
  return {run.T[0] / ref[0] - 1, run.T[1] / ref[1] - 1, run.T[2] / ref[2] - 1};
}

void report(const char* what, const ImplicitRun& run, const std::array<double, 3>& ref) {
  const auto e = relative_errors(run, ref);
  WARN(what << ": T = " << run.T[0] << ", " << run.T[1] << ", " << run.T[2] << " K (relative error "
            << e[0] << ", " << e[1] << ", " << e[2] << "); " << run.steps << " steps, "
            << run.mean_substeps << " sub-steps per step (max " << run.max_substeps << "), "
            << static_cast<double>(run.solves) / static_cast<double>(run.steps) << " solves per step, "
            << run.fallbacks << " BE fallbacks, " << run.mean_evaluations << " evaluations per solve (max "
            << run.max_evaluations << "), " << run.evaluations << " evaluations in all ("
            << static_cast<double>(run.evaluations) / static_cast<double>(run.steps) << " per step)");
}

}  // namespace

TEST_CASE("the reference integration is converged", "[implicit][parcel]") {
  // Halving the RK4 step changes T by 2e-7 (first order only at the 50 K switch of the
  // right-hand side; 4th order elsewhere): 1e-6 bounds it, 1e4 times below the 1% comparison.
  const auto& fine = converged_reference();
  const auto coarse = reference(100000);
  for (std::size_t k = 0; k < 3; ++k) CHECK(fine[k] == Approx(coarse[k]).epsilon(1e-6));
  WARN("static parcel reference T(0.1, 0.3, 0.5 tau) = " << fine[0] << ", " << fine[1] << ", "
                                                        << fine[2] << " K; t_cool(70 K) = "
                                                        << initial_cooling_time() / constants::year << " yr");
  CHECK(initial_cooling_time() / constants::year == Approx(4.6e5).epsilon(0.02));
}

TEST_CASE("error vs substep_cooling_times (TR-BDF2 and backward Euler), large and small steps", "[implicit][parcel][table]") {
  const auto& ref = converged_reference();
  const double t_cool = initial_cooling_time();
  for (auto scheme : {CoolingScheme::tr_bdf2, CoolingScheme::backward_euler}) {
    for (double k : {1.0, 0.5, 0.3, 0.25, 0.2, 0.15, 0.1, 0.05}) {
      for (double dt : {10.0 * t_cool, 0.01 * t_cool}) {
        const auto run = implicit_run(dt, ImplicitEnergyOptions{}, subcycling(k, scheme));
        const auto e = relative_errors(run, ref);
        WARN("| " << (scheme == CoolingScheme::tr_bdf2 ? "tr_bdf2" : "backward_euler") << " | " << k << " | "
                  << (dt > t_cool ? "10 t_cool" : "0.01 t_cool") << " | " << 100 * e[0] << "% / " << 100 * e[1]
                  << "% / " << 100 * e[2] << "% | " << run.mean_substeps << " (" << run.max_substeps << ") | "
                  << run.mean_evaluations << " | " << run.evaluations << " | " << run.fallbacks << " |");
      }
    }
  }
}

TEST_CASE("defaults (TR-BDF2, k = 0.2), large steps (10 t_cool): within 1% of the ODE", "[implicit][parcel]") {
  // Steps of 10 t_cool clipped at 0.1, 0.3, 0.5 tau (1.43, 2.87, 2.87 t_cool(70 K)), defaults:
  // tr_bdf2, step_relative, substep_cooling_times = 0.2, max_substeps = 256. Measured -0.29%,
  // -0.52%, -0.57% (second order: ~0.14 k^2 at 0.5 tau); the bound is the 1%, which
  // k = 0.3 only just meets (-0.99%) -- the reason the default is 0.2 (margin 1.7x).
  const auto& ref = converged_reference();
  const auto run = implicit_run(10.0 * initial_cooling_time(), ImplicitEnergyOptions{}, SubcyclingOptions{});
  report("dt = 10 t_cool, defaults (TR-BDF2)", run, ref);
  for (std::size_t k = 0; k < 3; ++k) {
    INFO("t = " << sample_times[k] << " tau: implicit " << run.T[k] << " K, reference " << ref[k]);
    CHECK(run.T[k] == Approx(ref[k]).epsilon(0.01));
  }
  CHECK(run.mean_evaluations <= 8.0);  // the budget per solve (measured ~5.5)
  CHECK(run.max_substeps <= 8);        // ceil(2.87 / 0.2 ...) = 8 at the longest step (measured 8)
  CHECK(run.fallbacks == 0);           // nothing stiff here: no backward-Euler fallback
  CHECK(run.T_max_increase <= 0.0);    // Q = 0: T never rises
}

TEST_CASE("defaults (TR-BDF2), small steps (0.01 t_cool): within 1% of the ODE", "[implicit][parcel]") {
  // dt = 0.01 t_cool < 0.2 t_cool: one TR-BDF2 sub-step (two solves) per step. The time
  // discretisation error is negligible (~1e-6); what remains is the step-relative stop test
  // (1e-3 of the change per solve) accumulated over 143-287 steps per interval: measured
  // +0.002%, -0.016%, -0.024%. The bound is the 1%.
  const auto& ref = converged_reference();
  const auto run = implicit_run(0.01 * initial_cooling_time(), ImplicitEnergyOptions{}, SubcyclingOptions{});
  report("dt = 0.01 t_cool, defaults (TR-BDF2)", run, ref);
  for (std::size_t k = 0; k < 3; ++k) {
    INFO("t = " << sample_times[k] << " tau: implicit " << run.T[k] << " K, reference " << ref[k]);
    CHECK(run.T[k] == Approx(ref[k]).epsilon(0.01));
  }
  CHECK(run.mean_evaluations <= 8.0);
  CHECK(run.max_substeps == 1);
  CHECK(run.fallbacks == 0);
}

TEST_CASE("TR-BDF2 sub-cycling converges at second order in substep_cooling_times", "[implicit][parcel]") {
  // Large steps (10 t_cool, clipped), error at 0.5 tau for k = 0.4, 0.2, 0.1: a second-order
  // method divides it by 4 per halving. We allow 3-5.5: pre-asymptotic at k = 0.4 and, at
  // k = 0.1, the stop-rule error (~2e-4) is no longer negligible against the 1.3e-3 left.
  const auto& ref = converged_reference();
  const double dt = 10.0 * initial_cooling_time();
  std::vector<double> errors;
  for (double k : {0.4, 0.2, 0.1}) errors.push_back(implicit_run(dt, ImplicitEnergyOptions{}, subcycling(k)).T[2] / ref[2] - 1);
  WARN("TR-BDF2 relative errors at 0.5 tau for substep_cooling_times = 0.4, 0.2, 0.1: " << errors[0] << ", "
                                                                                        << errors[1] << ", " << errors[2]);
  CHECK(errors[0] / errors[1] == Approx(4.25).margin(1.25));
  CHECK(errors[1] / errors[2] == Approx(4.25).margin(1.25));
  // backward-Euler sub-steps (scheme: backward_euler) at the same k are first order: 17% at 0.2
  const auto be = implicit_run(dt, ImplicitEnergyOptions{}, subcycling(0.2, CoolingScheme::backward_euler));
  report("dt = 10 t_cool, backward_euler sub-steps, k = 0.2", be, ref);
  CHECK(be.T[2] > 1.1 * ref[2]);
}

TEST_CASE("paper mode (backward Euler, no sub-cycling), large steps: stable, monotone, first order", "[implicit][parcel]") {
  const auto& ref = converged_reference();
  const double t_cool = initial_cooling_time();
  // scheme: backward_euler, substep_cooling_times = 0: one eq.-5.1 solve per step (the paper's
  // scheme, with its stop rule and with the default one). Backward Euler lags the exact decay but
  // stays bounded and monotone: measured 50.18, 32.29, 19.47 K (14%, 47%, 86% warm).
  for (const auto& o : {paper_rule(), ImplicitEnergyOptions{}}) {
    const auto run = implicit_run(10.0 * t_cool, o, no_subcycling());  // clipped at the sample times
    report(o.stop_rule == ImplicitStopRule::paper ? "dt = 10 t_cool, paper mode, paper rule"
                                                  : "dt = 10 t_cool, paper mode, step_relative",
           run, ref);
    CHECK(run.max_substeps == 1);
    CHECK(run.solves == run.steps);
    for (std::size_t k = 0; k < 3; ++k) {
      CHECK(run.T[k] > ref[k]);   // lags: never cools faster than the true solution
      CHECK(run.T[k] < T_start);  // but always cools
    }
    CHECK(run.T[2] < run.T[1]);
    CHECK(run.T[1] < run.T[0]);
    CHECK(run.T_max_increase <= 0.0);
    // paper rule: 6.3 (the 8). step_relative: 10 (its graduated bracket walks 1/16 ... 1/2
    // down before halving, and a 10 t_cool step moves T by ~30%); 12 is the stress-grid budget.
    CHECK(run.mean_evaluations <= (o.stop_rule == ImplicitStopRule::paper ? 8.0 : 12.0));
  }
  // First order: halving dt (0.4, 0.2, 0.1 t_cool) roughly halves the error at 0.5 tau.
  // BE's error ratio tends to 2; we allow 1.5-2.5 (pre-asymptotic at dt ~ t_cool).
  std::vector<double> errors;
  for (double f : {0.4, 0.2, 0.1}) errors.push_back(implicit_run(f * t_cool, ImplicitEnergyOptions{}, no_subcycling()).T[2] - ref[2]);
  WARN("paper mode errors at 0.5 tau for dt = 0.4, 0.2, 0.1 t_cool: " << errors[0] << ", " << errors[1] << ", " << errors[2] << " K");
  CHECK(errors[0] / errors[1] == Approx(2.0).margin(0.5));
  CHECK(errors[1] / errors[2] == Approx(2.0).margin(0.5));
}

TEST_CASE("paper stop rule (eq. 5.2) with small steps: evaluations and measured bias", "[implicit][parcel]") {
  // eq. 5.2 as printed stops at |f/u| < 1e-3, i.e. an error of up to 1e-3 u per solve whatever
  // the step; with dt = 0.01 t_cool (change per step ~1e-2 u) it over-cools. Paper mode (one
  // eq.-5.1 solve per step). We check the cost, that the bias is one-sided (cooler than the ODE)
  // and that it exceeds the 1% at 0.3 tau (measured -0.4%, -9.7%, -7.7%): the reason
  // step_relative is the default.
  const auto& ref = converged_reference();
  const auto run = implicit_run(0.01 * initial_cooling_time(), paper_rule(), no_subcycling());
  report("dt = 0.01 t_cool, paper rule, paper mode", run, ref);
  for (std::size_t k = 0; k < 3; ++k) CHECK(run.T[k] < ref[k]);
  CHECK(run.T[1] < 0.99 * ref[1]);
  CHECK(run.mean_evaluations <= 8.0);
}

TEST_CASE("TR-BDF2, huge steps (1e3 t_cool, max_substeps binding): no undershoot of 5 K, u > 0", "[implicit][parcel]") {
  // dt = 1e3 t_cool with at most 256 sub-steps: sub-steps of ~4 t_cool, where the trapezoidal
  // stage alone would go negative (target_1 < 0) and the explicit half of Lambda(T_k) would push
  // T below the 5 K cut-off. The guard redoes such sub-steps as backward Euler. The exact
  // solution reaches 5 K (Lambda = 0 at and below) and stays; we require T in [5 K - 0.01 K,
  // T_start], never rising, and u > 0 (checked in implicit_run). 0.01 K is the solver's bracket
  // resolution at the jump (tol 1e-3 of the change, ~65 K, would allow 0.07 K; measured ~0).
  const double t_cool = initial_cooling_time();
  const double dt = 1e3 * t_cool;
  const std::array<double, 3> samples = {dt / tau, 2 * dt / tau, 3 * dt / tau};  // one full step each
  for (int cap : {256, 16}) {  // the default cap (sub-steps of 3.9 t_cool) and a tighter one (62 t_cool)
    SubcyclingOptions sub;
    sub.max_substeps = cap;
    const auto run = implicit_run(dt, ImplicitEnergyOptions{}, sub, default_cooling(), T_start, samples);
    report(cap == 256 ? "dt = 1e3 t_cool, defaults" : "dt = 1e3 t_cool, max_substeps = 16", run, converged_reference());
    CHECK(run.max_substeps == cap);
    CHECK(run.fallbacks >= 1);  // the first, stiff sub-steps
    CHECK(run.T_min >= 5.0 - 0.01);
    for (double T : run.T) CHECK(T == Approx(5.0).margin(0.01));
    CHECK(run.T_max_increase <= 0.0);
    CHECK(run.mean_evaluations <= 12.0);  // jump-bound solves take a few more (stress budget 12)
  }
  // one TR-BDF2 step of 1e3 t_cool (no sub-cycling): stage 1 has target_1 < 0 (floored), the
  // guard falls back to eq. 5.1, whose root is the 5 K jump
  const auto one = implicit_run(dt, ImplicitEnergyOptions{}, subcycling(0.0), default_cooling(), T_start, samples);
  report("dt = 1e3 t_cool, one TR-BDF2 step", one, converged_reference());
  CHECK(one.fallbacks >= 1);
  CHECK(one.T_min >= 5.0 - 0.01);
  CHECK(one.T[0] == Approx(5.0).margin(0.01));
  CHECK(one.T_max_increase <= 0.0);
}

TEST_CASE("TR-BDF2 with cosmic-ray heating: the equilibrium is reached and held", "[implicit][parcel]") {
  // Lambda - Gamma(n, T) = 0 at T_eq (~55 K at the standard cloud, docs/physics/cooling.md §7). From 70 K
  // (cooling) and from 20 K (heating), with large (10 t_cool) and small steps, T approaches T_eq
  // monotonically, never crosses it, and stays there (1e-3 relative: the stop test's resolution).
  CoolingOptions o;
  o.cosmic_rays = true;
  const CoolingTable cr(o, {});
  auto net = [&](double T) { return cr.rates(n_tot, T, mol::dissociation_fraction(T, rho, cooling_test::gas)).total; };
  double lo = 20.0, hi = 70.0;
  REQUIRE(net(lo) < 0.0);
  REQUIRE(net(hi) > 0.0);
  for (int i = 0; i < 100; ++i) (net(0.5 * (lo + hi)) > 0.0 ? hi : lo) = 0.5 * (lo + hi);
  const double T_eq = 0.5 * (lo + hi);
  WARN("cosmic-ray equilibrium at the standard cloud: " << T_eq << " K");
  const double t_cool = initial_cooling_time();
  const std::array<double, 3> samples = {2.0, 4.0, 8.0};  // tau: many relaxation times
  for (double T_initial : {70.0, 20.0}) {
    for (double dt : {10.0 * t_cool, 1e3 * t_cool, 0.1 * t_cool}) {
      const auto run = implicit_run(dt, ImplicitEnergyOptions{}, SubcyclingOptions{}, cr, T_initial, samples);
      INFO("T_initial = " << T_initial << " K, dt = " << dt / t_cool << " t_cool: T = " << run.T[0] << ", "
                          << run.T[1] << ", " << run.T[2] << " K, lowest " << run.T_min << ", largest rise "
                          << run.T_max_increase << ", fallbacks " << run.fallbacks);
      for (double T : run.T) CHECK(T == Approx(T_eq).epsilon(1e-3));
      if (T_initial > T_eq) {
        CHECK(run.T_min >= T_eq * (1 - 1e-3));  // never overshoots below T_eq
        CHECK(run.T_max_increase <= 1e-3 * T_eq);
      } else {
        CHECK(run.T_min >= T_initial);
      }
    }
  }
}
