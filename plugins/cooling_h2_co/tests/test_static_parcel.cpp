// A static parcel at the standard cloud density cooling from 70 K: repeated implicit solves
// (eq. 5.1) against an independent, high-accuracy integration of du/dt = -Lambda/rho.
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

struct ImplicitRun {
  std::array<double, 3> T{};
  double mean_evaluations = 0.0;
  int max_evaluations = 0;
};

// Repeated implicit solves with step dt (the last step before each sample time is shortened).
ImplicitRun implicit_run(double dt, const ImplicitEnergyOptions& o) {
  static const mol::MolecularTable eos(cooling_test::gas, {});
  static const CoolingTable cooling(CoolingOptions{}, {});
  ImplicitRun run;
  double T = T_start, t = 0.0;
  long solves = 0, evaluations = 0;
  for (std::size_t k = 0; k < sample_times.size(); ++k) {
    const double t_end = sample_times[k] * tau;
    while (t < t_end * (1.0 - 1e-12)) {
      const double h = std::min(dt, t_end - t);
      ImplicitEnergyProblem p;
      p.T0 = T;
      p.target = eos.u(T, rho);  // Q = 0: static parcel
      p.dt = h;
      p.rho = rho;
      p.n = n_tot;
      const auto r = solve_temperature(
          p, [&](double T1) { return eos.u(T1, rho); },
          [&](double n, double T1) {
            return cooling.rates(n, T1, mol::dissociation_fraction(T1, rho, cooling_test::gas)).total;
          },
          o);
      REQUIRE(r.status == ImplicitEnergyStatus::converged);
      T = r.T1;
      t += h;
      ++solves;
      evaluations += r.evaluations;
      run.max_evaluations = std::max(run.max_evaluations, r.evaluations);
    }
    run.T[k] = T;
  }
  run.mean_evaluations = static_cast<double>(evaluations) / static_cast<double>(solves);
  return run;
}

double initial_cooling_time() {
  return rho * mol::u_of_T(T_start, rho, cooling_test::gas) / cooling_test::lambda(n_tot, T_start);
}

ImplicitEnergyOptions step_relative() {
  ImplicitEnergyOptions o;
  o.stop_rule = ImplicitStopRule::step_relative;
  return o;
}

}  // namespace

TEST_CASE("the reference integration is converged", "[implicit][parcel]") {
  // Halving the RK4 step changes T by 2e-7 (first order only at the 50 K switch of the
  // right-hand side; 4th order elsewhere): 1e-6 bounds it, 1e4 times below the 1% comparison.
  const auto fine = reference(200000), coarse = reference(100000);
  for (std::size_t k = 0; k < 3; ++k) CHECK(fine[k] == Approx(coarse[k]).epsilon(1e-6));
  WARN("static parcel reference T(0.1, 0.3, 0.5 tau) = " << fine[0] << ", " << fine[1] << ", "
                                                        << fine[2] << " K; t_cool(70 K) = "
                                                        << initial_cooling_time() / constants::year << " yr");
  CHECK(initial_cooling_time() / constants::year == Approx(4.6e5).epsilon(0.02));
}

TEST_CASE("small implicit steps reproduce the ODE to 1% (step-relative stop rule)", "[implicit][parcel]") {
  // Backward Euler is first order: with dt = 0.01 t_cool the global error is ~0.2% (measured),
  // so 1% is met with margin; it fails for dt >= 0.1 t_cool (errors 1.5-4%) or with the
  // paper's absolute stop rule (next test case).
  const auto ref = reference(200000);
  const auto run = implicit_run(0.01 * initial_cooling_time(), step_relative());
  for (std::size_t k = 0; k < 3; ++k) {
    INFO("t = " << sample_times[k] << " tau: implicit " << run.T[k] << " K, reference " << ref[k]);
    CHECK(run.T[k] == Approx(ref[k]).epsilon(0.01));
  }
  WARN("dt = 0.01 t_cool, step-relative rule: T = " << run.T[0] << ", " << run.T[1] << ", "
                                                    << run.T[2] << "; mean evaluations "
                                                    << run.mean_evaluations);
  CHECK(run.mean_evaluations <= 8.0);
}

TEST_CASE("paper stop rule (eq. 5.2) with small steps: evaluations and measured bias", "[implicit][parcel]") {
  // eq. 5.2 as printed stops at |f/u| < 1e-3, i.e. an error of up to 1e-3 u per solve whatever
  // the step; with dt = 0.01 t_cool (change per step ~1e-2 u) it over-cools. We check the cost
  // and that the bias is one-sided (cooler than the ODE), and report its size.
  const auto ref = reference(200000);
  const auto run = implicit_run(0.01 * initial_cooling_time(), ImplicitEnergyOptions{});
  for (std::size_t k = 0; k < 3; ++k) CHECK(run.T[k] < ref[k]);
  WARN("dt = 0.01 t_cool, paper rule: T = " << run.T[0] << ", " << run.T[1] << ", " << run.T[2]
                                            << " (relative error " << run.T[0] / ref[0] - 1 << ", "
                                            << run.T[1] / ref[1] - 1 << ", " << run.T[2] / ref[2] - 1
                                            << "); mean evaluations " << run.mean_evaluations);
  CHECK(run.mean_evaluations <= 8.0);
}

TEST_CASE("large implicit steps (10 t_cool) are stable, bounded and first order", "[implicit][parcel]") {
  const auto ref = reference(200000);
  const double t_cool = initial_cooling_time();
  // One step of 10 t_cool from 70 K: backward Euler lags the exact decay but stays bounded.
  {
    const auto run = implicit_run(10.0 * t_cool, ImplicitEnergyOptions{});  // clipped at 0.1 tau
    WARN("dt = 10 t_cool (clipped to the sample times): T = " << run.T[0] << ", " << run.T[1]
                                                              << ", " << run.T[2] << "; mean evaluations "
                                                              << run.mean_evaluations);
    for (std::size_t k = 0; k < 3; ++k) {
      CHECK(run.T[k] > ref[k]);           // lags: never cools faster than the true solution
      CHECK(run.T[k] < T_start);          // but always cools
    }
    CHECK(run.T[2] < run.T[1]);
    CHECK(run.T[1] < run.T[0]);
    CHECK(run.mean_evaluations <= 8.0);
  }
  // First order: halving dt (0.4, 0.2, 0.1 t_cool) roughly halves the error at 0.5 tau.
  // BE's error ratio tends to 2; we allow 1.5-2.5 (pre-asymptotic at dt ~ t_cool).
  std::vector<double> errors;
  for (double f : {0.4, 0.2, 0.1}) errors.push_back(implicit_run(f * t_cool, step_relative()).T[2] - ref[2]);
  WARN("errors at 0.5 tau for dt = 0.4, 0.2, 0.1 t_cool: " << errors[0] << ", " << errors[1] << ", " << errors[2] << " K");
  CHECK(errors[0] / errors[1] == Approx(2.0).margin(0.5));
  CHECK(errors[1] / errors[2] == Approx(2.0).margin(0.5));
}
