// The implicit energy solve of ML91 sec. 5 (eqs. 5.1-5.2; molecular.md sec. 3).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "cooling_test_support.hpp"
#include "h2_co_constants.hpp"
#include "implicit_energy.hpp"

using namespace cloudfall::cooling;
namespace mol = cloudfall::molecular;

namespace {

struct Parcel {
  double n, rho;
  double u(double T) const { return mol::u_of_T(T, rho, cooling_test::gas); }
  double net_cooling(double n_, double T) const {
    return cooling_rates(n_, T, mol::dissociation_fraction(T, rho, cooling_test::gas), options).total;
  }
  CoolingOptions options{};
};

Parcel parcel(double n) { return {n, cooling_test::rho_of_n(n)}; }

ImplicitEnergyResult step(const Parcel& p, double T0, double dt, double Q,
                          const ImplicitEnergyOptions& o = {}) {
  ImplicitEnergyProblem prob;
  prob.T0 = T0;
  prob.target = p.u(T0) + dt * Q;
  prob.dt = dt;
  prob.rho = p.rho;
  prob.n = p.n;
  return solve_temperature(prob, [&](double T) { return p.u(T); },
                           [&](double n, double T) { return p.net_cooling(n, T); }, o);
}

// f of eq. 5.1
double residual(const Parcel& p, double T0, double dt, double Q, double T) {
  return p.u(T) - p.u(T0) - dt * Q + dt * p.net_cooling(p.n, T) / p.rho;
}

// Root of eq. 5.1 by plain bisection to 1e-12 relative (reference solution).
double exact_root(const Parcel& p, double T0, double dt, double Q) {
  double lo = 1.0, hi = 1e5;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (residual(p, T0, dt, Q, mid) > 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

const double year = constants::year;

ImplicitEnergyOptions paper() {
  ImplicitEnergyOptions o;
  o.stop_rule = ImplicitStopRule::paper;
  return o;
}

}  // namespace

TEST_CASE("molecular.md sec. 5 anchor: 70 K, n = 36.21, Q = 0, dt = 1e5 yr -> 62.80 K",
          "[implicit][anchor]") {
  const Parcel p = parcel(36.21);
  // molecular.md sec. 3 (the paper's algorithm): reference implementation 62.804 K in 7
  // evaluations, exact root 62.807 K; the step-relative rule (the default) must agree
  const auto r = step(p, 70.0, 1e5 * year, 0.0, paper());
  const auto r_default = step(p, 70.0, 1e5 * year, 0.0);
  CHECK(r_default.status == ImplicitEnergyStatus::converged);
  CHECK(r_default.T1 == Approx(62.807).margin(0.005));
  CHECK(r_default.evaluations <= 8);
  CHECK(r.status == ImplicitEnergyStatus::converged);
  CHECK(r.T1 == Approx(62.80).margin(0.005));
  CHECK(exact_root(p, 70.0, 1e5 * year, 0.0) == Approx(62.807).margin(0.0005));
  CHECK(r.evaluations <= 8);
  CHECK(r.u1 == Approx(p.u(r.T1)).epsilon(1e-14));
  // eq. 5.2 residual
  CHECK(std::abs(residual(p, 70.0, 1e5 * year, 0.0, r.T1) / p.u(70.0)) < 1e-3);
}

namespace {

// The root of eq. 5.1 continuously connected to T0: scan from T0 in the direction of the
// change (factor 1 -+ 2e-3 per step) to the first sign change, then bisect to 1e-12. Where
// Lambda falls with T (H2 dissociation) eq. 5.1 can have several roots; this is the physical one
// for a step that is small compared with the cooling time.
double nearest_root(const Parcel& p, double T0, double dt, double Q) {
  const double f0 = residual(p, T0, dt, Q, T0);
  if (f0 == 0.0) return T0;
  const double factor = f0 > 0.0 ? 1.0 - 2e-3 : 1.0 + 2e-3;
  double a = T0, b = T0;
  while (true) {
    b = a * factor;
    if (b < 1.0 || b > 1e5) return b < 1.0 ? 1.0 : 1e5;
    if ((residual(p, T0, dt, Q, b) > 0.0) != (f0 > 0.0)) break;
    a = b;
  }
  double lo = std::min(a, b), hi = std::max(a, b);
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (residual(p, T0, dt, Q, mid) > 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

struct StressSummary {
  int solves = 0, max_evaluations = 0, over_one_percent = 0;
  double mean_evaluations = 0.0, worst_error_over_allowed = 0.0, worst_relative_error = 0.0;
};

// n in [1, 1e5], T0 in [5.5, 3000] K, dt in [1e2, 1e8] yr, Q = 0 (molecular.md sec. 3 ranges).
// `allowed(T0, T_star)` is the error bound asserted for each solve (negative: none).
template <class Allowed>
StressSummary stress(const ImplicitEnergyOptions& o, Allowed&& allowed) {
  StressSummary s;
  double evaluations = 0.0;
  for (double n : {1.0, 10.0, 100.0, 1e3, 1e4, 1e5}) {
    const Parcel p = parcel(n);
    for (double T0 : {5.5, 8.0, 20.0, 49.0, 52.0, 70.0, 150.0, 400.0, 900.0, 1500.0, 3000.0}) {
      for (double dt_yr : {1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8}) {
        const double dt = dt_yr * year;
        const auto r = step(p, T0, dt, 0.0, o);
        const double T_star = nearest_root(p, T0, dt, 0.0);
        INFO("n = " << n << ", T0 = " << T0 << ", dt = " << dt_yr << " yr, T1 = " << r.T1
                    << ", nearest root " << T_star);
        REQUIRE(r.status == ImplicitEnergyStatus::converged);
        CHECK(r.T1 > 0.0);
        CHECK(r.T1 <= T0 * (1 + 1e-12));  // Q = 0: pure cooling never heats
        const double error = std::abs(r.T1 - T_star), bound = allowed(T0, T_star);
        if (bound >= 0.0) {
          CHECK(error <= bound);
          s.worst_error_over_allowed = std::max(s.worst_error_over_allowed, error / bound);
        }
        s.worst_relative_error = std::max(s.worst_relative_error, error / T_star);
        if (error > 0.01 * T_star) ++s.over_one_percent;
        evaluations += r.evaluations;
        s.max_evaluations = std::max(s.max_evaluations, r.evaluations);
        ++s.solves;
      }
    }
  }
  s.mean_evaluations = evaluations / s.solves;
  return s;
}

}  // namespace

TEST_CASE("stress, step-relative rule: every solve within 1% of its change and of T", "[implicit]") {
  // The stop tests bound the bracket by 1e-3 min(|T1 - T0|, T1) or the residual by
  // 1e-3 min(|f(T0)|, u); the residual maps to a T error of 1e-3 (u/T u_T) T (u/T u_T up to ~6
  // with the dissociation energy in u) and to 1e-3 of the change times the ratio of mean to
  // local slope of f. 1e-2 min(|T0 - T*|, T*) (+1e-9 T0) bounds that; it fails if the solver
  // stops early or picks a root other than the nearest one.
  ImplicitEnergyOptions o;
  o.stop_rule = ImplicitStopRule::step_relative;
  const auto s = stress(o, [](double T0, double T_star) { return 1e-2 * std::min(std::abs(T0 - T_star), T_star) + 1e-9 * T0; });
  WARN("step_relative stress: " << s.solves << " solves, mean evaluations " << s.mean_evaluations
                                << ", max " << s.max_evaluations << ", worst error/bound "
                                << s.worst_error_over_allowed << ", worst |T1-T*|/T* "
                                << s.worst_relative_error);
  // Cost: on this grid the paper rule needs 6.6 evaluations on average, mostly bracketing
  // (up to 10 halvings from 3000 K); the graduated bracket adds up to 4 and the tighter stop
  // test 1-2, so 12 is the budget (measured 11.6; the parcel test below has 5.4).
  CHECK(s.mean_evaluations <= 12.0);
}

TEST_CASE("stress, paper rule (eq. 5.2): converges, bounded; measured accuracy", "[implicit]") {
  // The paper's rule gives no accuracy bound that holds everywhere (see implicit_energy.hpp):
  // we assert convergence, 0 < T1 <= T0 and the cost, and report the measured error.
  const auto s = stress(paper(), [](double, double) { return -1.0; });
  WARN("paper stress: " << s.solves << " solves, mean evaluations " << s.mean_evaluations << ", max "
                        << s.max_evaluations << ", worst |T1-T*|/T* " << s.worst_relative_error
                        << ", solves off by > 1%: " << s.over_one_percent);
  CHECK(s.mean_evaluations <= 8.0);
}

TEST_CASE("heating (Q > 0) brackets by doubling and raises T", "[implicit]") {
  const Parcel p = parcel(36.21);
  const double dt = 1e4 * year;
  const double Q = 5.0 * p.u(70.0) / dt;  // the step asks for 5x the energy
  const auto r = step(p, 70.0, dt, Q);
  CHECK(r.status == ImplicitEnergyStatus::converged);
  CHECK(r.T1 > 140.0);
  CHECK(std::abs(residual(p, 70.0, dt, Q, r.T1)) < 1e-3 * (p.u(70.0) + dt * Q) + 1e-300);
}

TEST_CASE("target <= 0 returns the floor, finite, without iterating", "[implicit]") {
  const Parcel p = parcel(100.0);
  const double dt = 1e5 * year;
  const double Q = -2.0 * p.u(300.0) / dt;  // strong expansion cooling: target < 0
  ImplicitEnergyOptions o;
  o.T_floor = 3.0;
  const auto r = step(p, 300.0, dt, Q, o);
  CHECK(r.status == ImplicitEnergyStatus::floored);
  CHECK(r.T1 == 3.0);
  CHECK(r.evaluations == 1);
  // a root just above the floor is still found
  const double Q_small = -(p.u(300.0) - p.u(3.5)) / dt;
  const auto r2 = step(p, 300.0, dt, Q_small, o);
  CHECK(r2.status == ImplicitEnergyStatus::converged);
  CHECK(r2.T1 >= 3.0);
  CHECK(r2.T1 < 3.6);
}

TEST_CASE("a root on the 50 K discontinuity ends at the jump", "[implicit]") {
  // Choose the step so that f jumps across zero at 50 K: the Delta-T test of eq. 5.2 ends the
  // iteration at the jump (molecular.md sec. 3 notes).
  const Parcel p = parcel(36.21);
  const double dt = 1e5 * year;
  const double below = residual(p, 70.0, dt, 0.0, 50.0 * (1 - 1e-12));
  const double above = residual(p, 70.0, dt, 0.0, 50.0);
  const double Q = 0.5 * (below + above) / dt;  // puts zero half-way up the jump
  const auto r = step(p, 70.0, dt, Q, paper());
  CHECK(r.status == ImplicitEnergyStatus::converged);
  CHECK(r.T1 == Approx(50.0).margin(0.2));
  // step-relative: the Illinois bracket closes onto the jump from both sides
  const auto r_default = step(p, 70.0, dt, Q);
  CHECK(r_default.status == ImplicitEnergyStatus::converged);
  CHECK(r_default.T1 == Approx(50.0).margin(0.2));
  CHECK(r.T1 == Approx(50.0).margin(0.2));
}

namespace {

ImplicitEnergyStep whole_step(const Parcel& p, double T0, double dt, double Q) {
  ImplicitEnergyStep s;
  s.T0 = T0;
  s.u_start = p.u(T0);
  s.heating = dt * Q;
  s.dt = dt;
  s.rho = p.rho;
  s.n = p.n;
  return s;
}

SubcycledEnergyResult subcycled(const Parcel& p, double T0, double dt, double Q, const SubcyclingOptions& sub,
                                const ImplicitEnergyOptions& o = {}) {
  return integrate_energy(whole_step(p, T0, dt, Q), [&](double T) { return p.u(T); },
                          [&](double n, double T) { return p.net_cooling(n, T); }, o, sub);
}

}  // namespace

TEST_CASE("sub-step count: ceil(dt / (k t_cool)), capped, 1 when off", "[implicit][subcycling]") {
  SubcyclingOptions s;
  s.substep_cooling_times = 0.2;
  s.max_substeps = 64;
  CHECK(substep_count(0.1, 1.0, s) == 1);   // dt < k t_cool
  CHECK(substep_count(0.2, 1.0, s) == 1);   // exactly one sub-step length
  CHECK(substep_count(0.21, 1.0, s) == 2);
  CHECK(substep_count(10.0, 1.0, s) == 50);
  CHECK(substep_count(100.0, 1.0, s) == 64);  // cap
  CHECK(substep_count(1.0, 0.0, s) == 1);     // no cooling: nothing to resolve
  CHECK(substep_count(1.0, std::numeric_limits<double>::infinity(), s) == 1);
  CHECK(substep_count(1.0, 1e-300, s) == 64);  // ratio overflows to inf: the cap
  s.substep_cooling_times = 0.0;
  CHECK(substep_count(100.0, 1.0, s) == 1);
  s.substep_cooling_times = 0.2;
  s.max_substeps = 1;
  CHECK(substep_count(100.0, 1.0, s) == 1);
}

TEST_CASE("sub-cycling: off is the single eq. 5.1 solve; on, n solves with Q held constant",
          "[implicit][subcycling]") {
  const Parcel p = parcel(36.21);
  const double dt = 1e6 * year;  // ~2.2 t_cool at 70 K
  SubcyclingOptions off;
  off.substep_cooling_times = 0.0;
  const auto single = step(p, 70.0, dt, 0.0);
  const auto r_off = subcycled(p, 70.0, dt, 0.0, off);
  CHECK(r_off.substeps == 1);
  CHECK(r_off.T1 == single.T1);
  CHECK(r_off.evaluations == single.evaluations);
  // on: n = ceil(dt / (0.25 t_cool)), the same as n manual eq.-5.1 solves of dt/n
  SubcyclingOptions on;
  on.substep_cooling_times = 0.25;
  on.max_substeps = 256;
  const double Q = 0.3 * p.u(70.0) / dt;  // some heating too
  const double t_cool = p.rho * p.u(70.0) / p.net_cooling(p.n, 70.0);
  const int n = static_cast<int>(std::ceil(dt / (0.25 * t_cool)));
  const auto r = subcycled(p, 70.0, dt, Q, on);
  REQUIRE(r.substeps == n);
  double T = 70.0, u = p.u(70.0);
  int evaluations = 0;
  for (int k = 0; k < n; ++k) {
    ImplicitEnergyProblem prob;
    prob.T0 = T;
    prob.target = u + dt / n * Q;
    prob.dt = dt / n;
    prob.rho = p.rho;
    prob.n = p.n;
    const auto rk = solve_temperature(prob, [&](double T1) { return p.u(T1); },
                                      [&](double n_, double T1) { return p.net_cooling(n_, T1); });
    T = rk.T1;
    u = rk.u1;
    evaluations += rk.evaluations;
  }
  CHECK(r.T1 == T);
  CHECK(r.u1 == u);
  CHECK(r.evaluations == evaluations);
  CHECK(r.status == ImplicitEnergyStatus::converged);
  // mean per solve within the 8; one sub-step crossing the 50 K H2 switch-on needs a few
  // more (measured 10), so the single worst solve is bounded loosely
  CHECK(r.evaluations <= 8 * r.substeps);
  CHECK(r.max_evaluations <= 16);
  // a pure-heating step (Lambda = 0 at 4 K, T stays below 5 K): sub-cycling is not triggered
  const auto cold = subcycled(p, 4.0, dt, 0.0, on);
  CHECK(cold.substeps == 1);
  CHECK(cold.T1 == Approx(4.0).epsilon(1e-9));
}
