// Pair sums (eqs. 2.2, 2.4-2.5, 2.7, 2.9-2.10): symmetry, conservation, sign of heat flow,
// thread-count independence, the time-step limit.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "sph_fixtures.hpp"

using namespace cloudfall;
using namespace cloudfall::sph;

namespace {

void evaluate(Solver& solver, State& s) {
  test::clear_derivatives(s);
  solver.density(s);
  test::ideal_gas_pressure(s);
  solver.forces(s);
}

struct Totals {
  double p[3] = {0, 0, 0}, p_scale = 0;  // sum m a, sum m |a|
  double L[3] = {0, 0, 0}, L_scale = 0;  // sum m r x a, sum m |r||a|
  double e = 0, e_scale = 0;             // sum m (v.a + du/dt), sum m (|v.a| + |du/dt|)
};

Totals totals(const Particles& p) {
  Totals t;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double a[3] = {p.ax[i], p.ay[i], p.az[i]}, r[3] = {p.x[i], p.y[i], p.z[i]};
    const double an = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    for (int d = 0; d < 3; ++d) t.p[d] += p.m[i] * a[d];
    t.p_scale += p.m[i] * an;
    t.L[0] += p.m[i] * (r[1] * a[2] - r[2] * a[1]);
    t.L[1] += p.m[i] * (r[2] * a[0] - r[0] * a[2]);
    t.L[2] += p.m[i] * (r[0] * a[1] - r[1] * a[0]);
    t.L_scale += p.m[i] * std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) * an;
    const double va = p.vx[i] * a[0] + p.vy[i] * a[1] + p.vz[i] * a[2];
    t.e += p.m[i] * (va + p.dudt[i]);
    t.e_scale += p.m[i] * (std::abs(va) + std::abs(p.dudt[i]));
  }
  return t;
}

}  // namespace

TEST_CASE("forces: a uniform state feels no pressure force", "[forces]") {
  for (Smoothing mode : {Smoothing::Global, Smoothing::Adaptive}) {
    State s;
    test::cubic_lattice(s, 12, 1.0, 1.0, true);
    for (auto& u : s.particles.u) u = 1.0;
    Solver solver(test::make_settings(mode, 50));
    evaluate(solver, s);
    const Particles& p = s.particles;
    // Scale of a single pair term: m P/rho^2 |grad W| ~ P/(rho h).
    const double scale = p.P[0] / (p.rho[0] * p.h[0]);
    double worst = 0, worst_dudt = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      worst = std::max({worst, std::abs(p.ax[i]), std::abs(p.ay[i]), std::abs(p.az[i])});
      worst_dudt = std::max(worst_dudt, std::abs(p.dudt[i]));
    }
    INFO("max |a| " << worst << " scale " << scale);
    // A perfect lattice: each neighbour's term is cancelled by its mirror image, up to the round-off
    // of ~60 terms of size `scale` (1e-16 each): 1e-12 of the scale.
    CHECK(worst < 1e-12 * scale);
    CHECK(worst_dudt == 0.0);  // v = 0: no compression, no viscosity, equal u: no conduction
  }
}

TEST_CASE("forces: antisymmetric pair forces conserve momentum and angular momentum and energy",
          "[forces]") {
  for (Smoothing mode : {Smoothing::Global, Smoothing::Adaptive}) {
    State s;
    test::random_cloud(s, 3000, 1.0, 5);  // random masses, velocities (compressing and not), energies
    Settings set = test::make_settings(mode, 40);
    set.conduction = 0.25;
    Solver solver(set);
    evaluate(solver, s);
    const Totals t = totals(s.particles);
    INFO("mode " << (mode == Smoothing::Global ? "global" : "adaptive") << " sum m a = (" << t.p[0] << ", "
                 << t.p[1] << ", " << t.p[2] << ") of " << t.p_scale << "; energy rate " << t.e << " of "
                 << t.e_scale);
    // Each pair term appears twice with opposite signs, bit-for-bit the same magnitude; the sums
    // over ~1e5 pair terms in different orders leave round-off ~1e-16 x sqrt(terms) x scale: 1e-13.
    for (int d = 0; d < 3; ++d) CHECK(std::abs(t.p[d]) < 1e-13 * t.p_scale);
    // Central pair forces (along r_ij): angular momentum to round-off as well.
    for (int d = 0; d < 3; ++d) CHECK(std::abs(t.L[d]) < 1e-13 * t.L_scale);
    // Total energy (kinetic + thermal) rate: eq. 2.7 (or its grad-h form) balances eq. 2.2 exactly
    // and conduction moves energy between particles only.
    CHECK(std::abs(t.e) < 1e-13 * t.e_scale);
  }
}

TEST_CASE("forces: periodic box conserves momentum to round-off", "[forces]") {
  State s;
  test::cubic_lattice(s, 12, 1.0, 1.0, true, 3, 0.3, 9);
  Particles& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.u[i] = 1.0 + 0.5 * std::sin(6.283 * p.x[i]);
    p.vx[i] = 0.3 * std::cos(6.283 * p.y[i]);
  }
  Solver solver(test::make_settings(Smoothing::Global, 50));
  evaluate(solver, s);
  const Totals t = totals(p);
  // The periodic image shift rounds x_j + L once per pair: still round-off, 1e-13 of the scale.
  for (int d = 0; d < 3; ++d) CHECK(std::abs(t.p[d]) < 1e-13 * t.p_scale);
}

TEST_CASE("conduction: conserves sum m u exactly and heat flows from hot to cold", "[forces][conduction]") {
  for (Smoothing mode : {Smoothing::Global, Smoothing::Adaptive}) {
    State s;
    test::cubic_lattice(s, 12, 1.0, 1.0, true, 3, 0.2, 4);
    Particles& p = s.particles;
    for (std::size_t i = 0; i < p.size(); ++i) p.u[i] = p.x[i] < 0.5 ? 3.0 : 1.0;  // hot half, cold half
    Settings set = test::make_settings(mode, 50);
    set.conduction = 0.25;
    Solver solver(set);
    test::clear_derivatives(s);
    solver.density(s);
    // No pressure and no motion: du/dt is the conduction term alone.
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.P[i] = 0;
      p.cs[i] = 1.0;
    }
    solver.forces(s);
    double sum = 0, scale = 0, variance_rate = 0, hot = 0, cold = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      sum += p.m[i] * p.dudt[i];
      scale += p.m[i] * std::abs(p.dudt[i]);
      variance_rate += p.m[i] * p.u[i] * p.dudt[i];  // d/dt (1/2 sum m u^2)
      (p.u[i] > 2 ? hot : cold) += p.m[i] * p.dudt[i];
    }
    INFO("sum m du/dt = " << sum << " of " << scale);
    CHECK(scale > 0);
    // Pair terms cancel bit-for-bit in magnitude; only summation order differs: 1e-13.
    CHECK(std::abs(sum) < 1e-13 * scale);
    CHECK(hot < 0);   // the hot half loses energy
    CHECK(cold > 0);  // the cold half gains it
    CHECK(variance_rate < 0);  // each pair contributes -(u_i - u_j)^2 x (positive): contrasts decay
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.u[i] > 2) REQUIRE(p.dudt[i] <= 0);
      else REQUIRE(p.dudt[i] >= 0);
    }
  }
}

TEST_CASE("conduction: g = 0 switches it off", "[forces][conduction]") {
  State s;
  test::cubic_lattice(s, 10, 1.0, 1.0, true);
  Particles& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) p.u[i] = p.x[i] < 0.5 ? 3.0 : 1.0;
  Settings set = test::make_settings(Smoothing::Global, 50);
  set.conduction = 0;
  Solver solver(set);
  test::clear_derivatives(s);
  solver.density(s);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.P[i] = 0;
    p.cs[i] = 1.0;
  }
  solver.forces(s);
  for (double d : p.dudt) REQUIRE(d == 0.0);
}

TEST_CASE("viscosity: approaching particles are braked and heated", "[forces][viscosity]") {
  State s;
  test::cubic_lattice(s, 12, 1.0, 1.0, true);
  Particles& p = s.particles;
  // Converging flow along x: v = -sin(2 pi x), compressing about x = 0.5... and P = 0.
  for (std::size_t i = 0; i < p.size(); ++i) p.vx[i] = 0.5 - p.x[i] > 0 ? 0.2 : -0.2;
  Settings set = test::make_settings(Smoothing::Global, 50);
  set.conduction = 0;
  Solver solver(set);
  test::clear_derivatives(s);
  solver.density(s);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.P[i] = 0;
    p.cs[i] = 0.1;
  }
  solver.forces(s);
  double heating = 0, work = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    REQUIRE(p.dudt[i] >= 0);  // Pi_ij >= 0 and v_ij . grad W >= 0 where mu_ij < 0: dissipation only
    heating += p.m[i] * p.dudt[i];
    work += p.m[i] * (p.vx[i] * p.ax[i] + p.vy[i] * p.ay[i] + p.vz[i] * p.az[i]);
  }
  CHECK(heating > 0);
  CHECK(work < 0);  // kinetic energy is lost...
  CHECK(std::abs(heating + work) < 1e-13 * heating);  // ...into heat
}

TEST_CASE("forces: results do not depend on the thread count", "[forces][threads]") {
  const int threads_before = omp_get_max_threads();
  for (Smoothing mode : {Smoothing::Global, Smoothing::Adaptive}) {
    std::vector<double> ref[6];
    double dt_ref = 0;
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      State s;
      test::random_cloud(s, 6000, 1.0, 21);
      Solver solver(test::make_settings(mode, 50));
      evaluate(solver, s);
      const double dt = solver.dt_limit(s);
      const Particles& p = s.particles;
      const std::vector<double>* now[6] = {&p.rho, &p.h, &p.ax, &p.ay, &p.az, &p.dudt};
      if (threads == 1) {
        for (int k = 0; k < 6; ++k) ref[k] = *now[k];
        dt_ref = dt;
      } else {
        // A gather in a fixed neighbour order: the same bits, not just the same to round-off.
        for (int k = 0; k < 6; ++k) REQUIRE(*now[k] == ref[k]);
        REQUIRE(dt == dt_ref);
      }
    }
  }
  omp_set_num_threads(threads_before);
}

TEST_CASE("time step: Courant with viscosity and the force criterion", "[forces][timestep]") {
  State s;
  test::cubic_lattice(s, 10, 1.0, 1.0, true);
  for (auto& u : s.particles.u) u = 0.9;
  Settings set = test::make_settings(Smoothing::Global, 50);
  Solver solver(set);
  evaluate(solver, s);
  const Particles& p = s.particles;
  // At rest and uniform: mu = 0, a ~ 0, so dt = C h / (c + 1.2 alpha c).
  const double expected = set.courant * p.h[0] / (p.cs[0] * (1.0 + 1.2 * set.alpha));
  CHECK(solver.dt_limit(s) == Approx(expected).epsilon(1e-14));
  // A large acceleration takes over: C_force (h/|a|)^(1/2).
  s.particles.ax[3] = 1e8;
  CHECK(solver.dt_limit(s) == Approx(set.force_factor * std::sqrt(p.h[3] / 1e8)).epsilon(1e-14));
}
