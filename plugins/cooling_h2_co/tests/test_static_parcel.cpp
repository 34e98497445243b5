// A static parcel at the standard cloud density cooling from 70 K: repeated implicit updates
// (eq. 5.1, sub-cycled by default) against an independent, high-accuracy integration of
// du/dt = -Lambda/rho. The validation: 1% in T at 0.1, 0.3, 0.5 tau with large steps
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
const double tau = 6.67e6 * constants::year;  // code time unit (R^3/GM)^1/2 (molecular.md 4.2)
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
  double mean_evaluations = 0.0;  // per eq.-5.1 solve (sub-step)
  int max_evaluations = 0;        // in one solve
  double mean_substeps = 0.0;     // solves per step
  int max_substeps = 0;
  long steps = 0, solves = 0, evaluations = 0;
};

// Repeated implicit updates with step dt (the last step before each sample time is shortened),
// each through integrate_energy (sub-cycled per `sub`; substep_cooling_times = 0: one solve).
ImplicitRun implicit_run(double dt, const ImplicitEnergyOptions& o, const SubcyclingOptions& sub) {
  static const mol::MolecularTable eos(cooling_test::gas, {});
  static const CoolingTable cooling(CoolingOptions{}, {});
  ImplicitRun run;
  double T = T_start, t = 0.0;
  for (std::size_t k = 0; k < sample_times.size(); ++k) {
    const double t_end = sample_times[k] * tau;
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
      T = r.T1;
      t += h;
      ++run.steps;
      run.solves += r.substeps;
      run.evaluations += r.evaluations;
      run.max_evaluations = std::max(run.max_evaluations, r.max_evaluations);
      run.max_substeps = std::max(run.max_substeps, r.substeps);
    }
    run.T[k] = T;
  }
  run.mean_evaluations = static_cast<double>(run.evaluations) / static_cast<double>(run.solves);
  run.mean_substeps = static_cast<double>(run.solves) / static_cast<double>(run.steps);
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

SubcyclingOptions no_subcycling() {
  SubcyclingOptions s;
  s.substep_cooling_times = 0.0;
  return s;
}

SubcyclingOptions subcycling(double substep_cooling_times) {
  SubcyclingOptions s;
  s.substep_cooling_times = substep_cooling_times;
  return s;
}

void report(const char* what, const ImplicitRun& run, const std::array<double, 3>& ref) {
  WARN(what << ": T = " << run.T[0] << ", " << run.T[1] << ", " << run.T[2] << " K (relative error "
            << run.T[0] / ref[0] - 1 << ", " << run.T[1] / ref[1] - 1 << ", " << run.T[2] / ref[2] - 1
            << "); " << run.steps << " steps, " << run.mean_substeps << " sub-steps per step (max "
            << run.max_substeps << "), " << run.mean_evaluations << " evaluations per solve (max "
            << run.max_evaluations << "), " << run.evaluations << " evaluations in all");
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

TEST_CASE("defaults, large steps (10 t_cool): sub-cycled eq. 5.1 follows the ODE to 1%", "[implicit][parcel]") {
  // Steps of 10 t_cool clipped at 0.1, 0.3, 0.5 tau (1.43, 2.87, 2.87 t_cool(70 K)), defaults:
  // step_relative, substep_cooling_times = 0.008, max_substeps = 256. Each sub-step is a
  // backward-Euler step, so the error is first order in the sub-step: ~0.9 substep_cooling_times
  // at 0.5 tau (next test case), measured 0.16%, 0.54%, 0.72%. The bound is the 1%;
  // substep_cooling_times = 0.012 already gives 1.09% at 0.5 tau and fails it.
  const auto& ref = converged_reference();
  const auto run = implicit_run(10.0 * initial_cooling_time(), ImplicitEnergyOptions{}, SubcyclingOptions{});
  report("dt = 10 t_cool, defaults (sub-cycled)", run, ref);
  for (std::size_t k = 0; k < 3; ++k) {
    INFO("t = " << sample_times[k] << " tau: implicit " << run.T[k] << " K, reference " << ref[k]);
    CHECK(run.T[k] == Approx(ref[k]).epsilon(0.01));
    CHECK(run.T[k] > ref[k]);  // backward Euler lags: never cools faster than the ODE
  }
  CHECK(run.mean_evaluations <= 8.0);  // the budget per solve (measured 5.4)
  CHECK(run.max_substeps <= 256);      // the cap is not reached (measured 180)
}

TEST_CASE("defaults, small steps (0.01 t_cool): within 1% of the ODE", "[implicit][parcel]") {
  // dt = 0.01 t_cool is only just above 0.008 t_cool: 1-2 sub-steps per step. Measured 0.17%,
  // 0.35%, 0.39%: the first-order error of ~0.005 t_cool sub-steps plus the step-relative stop
  // test (1e-3 of the change per solve). The bound is the 1%.
  const auto& ref = converged_reference();
  const auto run = implicit_run(0.01 * initial_cooling_time(), ImplicitEnergyOptions{}, SubcyclingOptions{});
  report("dt = 0.01 t_cool, defaults", run, ref);
  for (std::size_t k = 0; k < 3; ++k) {
    INFO("t = " << sample_times[k] << " tau: implicit " << run.T[k] << " K, reference " << ref[k]);
    CHECK(run.T[k] == Approx(ref[k]).epsilon(0.01));
  }
  CHECK(run.mean_evaluations <= 8.0);  // measured 5.4
}

TEST_CASE("sub-cycling converges at first order in substep_cooling_times", "[implicit][parcel]") {
  // Large steps (10 t_cool, clipped): halving the sub-step roughly halves the error at 0.5 tau
  // (measured 0.069 -> 0.036 -> 0.018 for k = 0.08, 0.04, 0.02). Ratio 2 is the asymptotic value
  // of a first-order method; 1.5-2.5 allows the pre-asymptotic range and the stop-rule error.
  // It also shows why the default is small: 0.1-0.3 t_cool sub-steps are still 9-22% off.
  const auto& ref = converged_reference();
  const double dt = 10.0 * initial_cooling_time();
  std::vector<double> errors;
  for (double k : {0.08, 0.04, 0.02}) errors.push_back(implicit_run(dt, ImplicitEnergyOptions{}, subcycling(k)).T[2] / ref[2] - 1);
  WARN("relative errors at 0.5 tau for substep_cooling_times = 0.08, 0.04, 0.02: " << errors[0] << ", "
                                                                                    << errors[1] << ", " << errors[2]);
  CHECK(errors[0] / errors[1] == Approx(2.0).margin(0.5));
  CHECK(errors[1] / errors[2] == Approx(2.0).margin(0.5));
  const auto coarse = implicit_run(dt, ImplicitEnergyOptions{}, subcycling(0.2));
  report("dt = 10 t_cool, substep_cooling_times = 0.2", coarse, ref);
  CHECK(coarse.T[2] > 1.05 * ref[2]);  // not enough for 1%: the reason for the 0.008 default
}

TEST_CASE("paper stop rule (eq. 5.2) with small steps: evaluations and measured bias", "[implicit][parcel]") {
  // eq. 5.2 as printed stops at |f/u| < 1e-3, i.e. an error of up to 1e-3 u per solve whatever
  // the step; with dt = 0.01 t_cool (change per step ~1e-2 u) it over-cools. One solve per step
  // (no sub-cycling, which would only add solves and bias). We check the cost, that the bias is
  // one-sided (cooler than the ODE) and that it exceeds the 1% at 0.3 tau (measured
  // -0.4%, -9.7%, -7.7%): the reason step_relative is the default.
  const auto& ref = converged_reference();
  const auto run = implicit_run(0.01 * initial_cooling_time(), paper_rule(), no_subcycling());
  report("dt = 0.01 t_cool, paper rule, no sub-cycling", run, ref);
  for (std::size_t k = 0; k < 3; ++k) CHECK(run.T[k] < ref[k]);
  CHECK(run.T[1] < 0.99 * ref[1]);
  CHECK(run.mean_evaluations <= 8.0);
}

TEST_CASE("without sub-cycling, large steps (10 t_cool) are stable, bounded and first order", "[implicit][parcel]") {
  const auto& ref = converged_reference();
  const double t_cool = initial_cooling_time();
  // substep_cooling_times = 0: one eq.-5.1 solve per step (the paper's scheme, with its stop rule
  // and with the default one). Backward Euler lags the exact decay but stays bounded and
  // monotone: measured 50.18, 32.29, 19.47 K (14%, 47%, 86% warm).
  for (const auto& o : {paper_rule(), ImplicitEnergyOptions{}}) {
    const auto run = implicit_run(10.0 * t_cool, o, no_subcycling());  // clipped at the sample times
    report(o.stop_rule == ImplicitStopRule::paper ? "dt = 10 t_cool, no sub-cycling, paper rule"
                                                  : "dt = 10 t_cool, no sub-cycling, step_relative",
           run, ref);
    CHECK(run.max_substeps == 1);
    for (std::size_t k = 0; k < 3; ++k) {
      CHECK(run.T[k] > ref[k]);           // lags: never cools faster than the true solution
      CHECK(run.T[k] < T_start);          // but always cools
    }
    CHECK(run.T[2] < run.T[1]);
    CHECK(run.T[1] < run.T[0]);
    // paper rule: 6.3 (the 8). step_relative: 10 (its graduated bracket walks 1/16 ... 1/2
    // down before halving, and a 10 t_cool step moves T by ~30%); 12 is the stress-grid budget.
    CHECK(run.mean_evaluations <= (o.stop_rule == ImplicitStopRule::paper ? 8.0 : 12.0));
  }
  // First order: halving dt (0.4, 0.2, 0.1 t_cool) roughly halves the error at 0.5 tau.
  // BE's error ratio tends to 2; we allow 1.5-2.5 (pre-asymptotic at dt ~ t_cool).
  std::vector<double> errors;
  for (double f : {0.4, 0.2, 0.1}) errors.push_back(implicit_run(f * t_cool, ImplicitEnergyOptions{}, no_subcycling()).T[2] - ref[2]);
  WARN("errors at 0.5 tau for dt = 0.4, 0.2, 0.1 t_cool (no sub-cycling): " << errors[0] << ", " << errors[1] << ", " << errors[2] << " K");
  CHECK(errors[0] / errors[1] == Approx(2.0).margin(0.5));
  CHECK(errors[1] / errors[2] == Approx(2.0).margin(0.5));
}
