// Tests of the direct-summation gravity: kernel, pair, momentum, uniform-sphere force and energy.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "direct_gravity.hpp"
#include "direct_sum.hpp"
#include "softened_kernel.hpp"
#include <cloudfall/testing.hpp>

#include "active_selection.hpp"

using namespace cloudfall;
using cloudfall::plugins::DirectGravity;
namespace dg = cloudfall::direct_gravity;

namespace {

double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

// N equal-mass particles, total mass 1, uniformly at random in the unit sphere (eq. 8.1 by rejection).
void random_sphere(Particles& p, std::size_t n, unsigned seed) {
  std::mt19937_64 g(seed);
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double x, y, z;
    do {
      x = 2 * uniform01(g) - 1, y = 2 * uniform01(g) - 1, z = 2 * uniform01(g) - 1;
    } while (x * x + y * y + z * z > 1);
    p.id[i] = static_cast<std::int64_t>(i);
    p.x[i] = x, p.y[i] = y, p.z[i] = z;
    p.vx[i] = p.vy[i] = p.vz[i] = 0;
    p.ax[i] = p.ay[i] = p.az[i] = 0;
    p.m[i] = 1.0 / n;
    p.h[i] = 0.02 + 0.04 * uniform01(g);
  }
}

DirectGravity make_direct(std::initializer_list<std::pair<std::string, ParamValue>> given) {
  return DirectGravity(testing::resolve_params(DirectGravity::describe(), given), RunContext{});
}

struct Momentum {
  double px = 0, py = 0, pz = 0, scale = 0;  // scale = Σ m |a| (or Σ m |v|)
};

Momentum mass_weighted_sum(const std::vector<double>& m, const std::vector<double>& ax,
                           const std::vector<double>& ay, const std::vector<double>& az) {
  Momentum s;
  for (std::size_t i = 0; i < m.size(); ++i) {
    s.px += m[i] * ax[i], s.py += m[i] * ay[i], s.pz += m[i] * az[i];
    s.scale += m[i] * std::sqrt(ax[i] * ax[i] + ay[i] * ay[i] + az[i] * az[i]);
  }
  return s;
}

}  // namespace

TEST_CASE("direct gravity: softened kernel: force is -dphi/dr and both are continuous at q = 1 and 2", "[gravity_direct]") {
  const double eps = 0.3;
  // Central difference with step d: truncation ~ d² φ''' ~ 1e-10 relative, rounding ~ 1e-16/d ~ 1e-11.
  const double d = 1e-5 * eps;
  for (double q = 0.05; q < 3.0; q += 0.05) {
    const double r = q * eps;
    if (std::abs(q - 1) < 1e-9 || std::abs(q - 2) < 1e-9) continue;  // the pieces' joins: see below
    const double dphi = (dg::softened_pair_at(r + d, eps).potential - dg::softened_pair_at(r - d, eps).potential) / (2 * d);
    const double force_r = dg::softened_pair_at(r, eps).force * r;  // |a| = F r for a unit mass
    INFO("q = " << q);
    CHECK(force_r == Approx(dphi).epsilon(1e-7));
  }
  for (double qj : {1.0, 2.0}) {
    const auto below = dg::softened_pair_at(qj * eps * (1 - 1e-13), eps);
    const auto above = dg::softened_pair_at(qj * eps * (1 + 1e-13), eps);
    CHECK(below.potential == Approx(above.potential).epsilon(1e-11));
    CHECK(below.force == Approx(above.force).epsilon(1e-11));
  }
  // Centre: φ(0) = −7/(5ε), F(0) = 4/(3ε³) (the kernel's central density 1/(πε³) gives 4π/3 × that).
  CHECK(dg::softened_pair_at(0.0, eps).potential == Approx(-1.4 / eps).epsilon(1e-14));
  CHECK(dg::softened_pair_at(1e-9, eps).force == Approx(4.0 / (3.0 * eps * eps * eps)).epsilon(1e-12));
}

TEST_CASE("direct gravity: softened kernel: exactly Newtonian from 2 eps on", "[gravity_direct]") {
  const double eps = 0.1;
  for (double q : {2.0, 2.0000001, 2.5, 7.0, 1e3}) {
    const double r = q * eps;
    const auto k = dg::softened_pair_at(r, eps);
    // Only the roundings of 1/sqrt(r²) and its cube separate F r from 1/r²: 4 ulp.
    CHECK(k.force * r == Approx(1.0 / (r * r)).epsilon(1e-15));
    CHECK(k.potential == Approx(-1.0 / r).epsilon(1e-15));
  }
  // Just inside 2 eps it is softer than Newtonian.
  CHECK(dg::softened_pair_at(1.99 * eps, eps).force < 1.0 / std::pow(1.99 * eps, 3));
}

TEST_CASE("direct gravity: a pair through the plugin is Newtonian beyond 2 eps and equal and opposite", "[gravity_direct]") {
  for (const std::string mode : {"fixed", "smoothing_length"}) {
    State s;
    Particles& p = s.particles;
    p.resize(2);
    const double r = 0.7;
    p.x = {0.1, 0.1 + r * 0.6};
    p.y = {-0.2, -0.2 + r * 0.8};
    p.z = {0.3, 0.3};
    p.m = {0.25, 0.75};
    p.h = {0.1, 0.15};  // smoothing_length mode: eps_ij = 0.125, 2 eps < r
    p.id = {0, 1};
    std::fill(p.ax.begin(), p.ax.end(), 0.0), std::fill(p.ay.begin(), p.ay.end(), 0.0),
        std::fill(p.az.begin(), p.az.end(), 0.0);
    DirectGravity g = mode == "fixed" ? make_direct({{"softening", 0.3}}) : make_direct({{"softening_mode", std::string(mode)}});
    g.setup(s);
    g.accelerations(s);
    INFO(mode);
    const double dx = p.x[1] - p.x[0], dy = p.y[1] - p.y[0];
    const double rr = std::sqrt(dx * dx + dy * dy);
    CHECK(p.ax[0] == Approx(0.75 * dx / (rr * rr * rr)).epsilon(1e-14));
    CHECK(p.ay[0] == Approx(0.75 * dy / (rr * rr * rr)).epsilon(1e-14));
    CHECK(p.az[0] == 0.0);
    CHECK(p.phi[0] == Approx(-0.75 / rr).epsilon(1e-14));
    CHECK(p.phi[1] == Approx(-0.25 / rr).epsilon(1e-14));
    // F_ij is computed bit-identically in both rows, so the pair forces differ only by the rounding of
    // m_j F d against m_i F d: relative 1 ulp-ish.
    CHECK(p.m[0] * p.ax[0] == Approx(-p.m[1] * p.ax[1]).epsilon(4e-16));
    CHECK(p.m[0] * p.ay[0] == Approx(-p.m[1] * p.ay[1]).epsilon(4e-16));
  }
}

TEST_CASE("direct gravity: equal masses and unequal h: the pair accelerations are exact negatives", "[gravity_direct]") {
  std::vector<double> x{0.0, 0.013}, y{0.0, -0.007}, z{0.0, 0.021}, m{0.5, 0.5}, eps{0.02, 0.05};
  std::vector<double> gx(2), gy(2), gz(2), phi(2);
  dg::DirectSumInput in{x.data(), y.data(), z.data(), m.data(), eps.data(), 2, dg::SofteningMode::SmoothingLength, 0, 1};
  dg::direct_sum(in, gx.data(), gy.data(), gz.data(), phi.data());
  CHECK(gx[0] == -gx[1]);  // bitwise
  CHECK(gy[0] == -gy[1]);
  CHECK(gz[0] == -gz[1]);
  CHECK(phi[0] == Approx(phi[1]).epsilon(1e-15));  // equal up to the rounding of the self-term removal
  CHECK(gx[0] > 0);  // softened (inside 2 eps_ij) but attractive
}

TEST_CASE("direct gravity: sum of m a vanishes to round-off", "[gravity_direct]") {
  for (const std::string mode : {"fixed", "smoothing_length"}) {
    State s;
    random_sphere(s.particles, 3000, 7);
    for (std::size_t i = 0; i < s.particles.size(); ++i) s.particles.m[i] *= 0.5 + (i % 7) / 7.0;  // unequal
    DirectGravity g = mode == "fixed" ? make_direct({{"softening", 0.03}}) : make_direct({{"softening_mode", std::string(mode)}});
    g.setup(s);
    g.accelerations(s);
    const Momentum sum = mass_weighted_sum(s.particles.m, s.particles.ax, s.particles.ay, s.particles.az);
    const double rel = std::sqrt(sum.px * sum.px + sum.py * sum.py + sum.pz * sum.pz) / sum.scale;
    INFO(mode << ": |sum m a| / sum m|a| = " << rel);
    // Each row sum of N terms carries ~ sqrt(N) ulp of its largest terms; the N rows' errors add at random:
    // ~ 1e-16 sqrt(N) ~ 5e-15 of Σ m|a|. A sign error or a non-symmetric ε_ij gives ~ 1e-3.
    CHECK(rel < 1e-14);
  }
}

TEST_CASE("direct gravity: total momentum over 100 leapfrog steps: change < 1e-12 relative", "[gravity_direct]") {
  State s;
  Particles& p = s.particles;
  random_sphere(p, 800, 11);
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {  // solid-body rotation plus a bulk drift
    p.vx[i] = -0.5 * p.y[i] + 0.1;
    p.vy[i] = 0.5 * p.x[i];
  }
  auto momentum = [&] {
    Momentum m;
    for (std::size_t i = 0; i < n; ++i) {
      m.px += p.m[i] * p.vx[i], m.py += p.m[i] * p.vy[i], m.pz += p.m[i] * p.vz[i];
      m.scale += p.m[i] * std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    }
    return m;
  };
  DirectGravity g = make_direct({{"softening_mode", std::string("smoothing_length")}});
  g.setup(s);
  const Momentum p0 = momentum();
  const double dt = 0.005;
  for (int step = 0; step < 100; ++step) {  // kick-drift-kick
    std::fill(p.ax.begin(), p.ax.end(), 0.0), std::fill(p.ay.begin(), p.ay.end(), 0.0), std::fill(p.az.begin(), p.az.end(), 0.0);
    g.accelerations(s);
    for (std::size_t i = 0; i < n; ++i) {
      p.vx[i] += dt * p.ax[i], p.vy[i] += dt * p.ay[i], p.vz[i] += dt * p.az[i];
      p.x[i] += dt * p.vx[i], p.y[i] += dt * p.vy[i], p.z[i] += dt * p.vz[i];
    }
  }
  const Momentum p1 = momentum();
  const double change = std::sqrt(std::pow(p1.px - p0.px, 2) + std::pow(p1.py - p0.py, 2) + std::pow(p1.pz - p0.pz, 2));
  INFO("|P(100) - P(0)| / sum m|v| = " << change / p0.scale);
  CHECK(change / p0.scale < 1e-12);
}

TEST_CASE("direct gravity: uniform sphere: radial force matches -GMr/R^3 and E_pot matches -3/5 GM^2/R", "[gravity_direct]") {
  constexpr std::size_t n = 4000;
  State s;
  random_sphere(s.particles, n, 2026);
  DirectGravity g = make_direct({{"softening", 0.02}});
  g.setup(s);
  g.accelerations(s);
  const Particles& p = s.particles;
  // The expected field at a particle from the other N-1 is (N-1)/N of the continuum's; softening changes
  // nothing for points more than 2 eps inside the surface. Inner region 0.2 < r < 0.8.
  double sum = 0, sum2 = 0;
  int count = 0;
  double e_pot = 0;
  for (std::size_t i = 0; i < n; ++i) {
    e_pot += 0.5 * p.m[i] * p.phi[i];
    const double r = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
    if (r < 0.2 || r > 0.8) continue;
    const double gr = (p.ax[i] * p.x[i] + p.ay[i] * p.y[i] + p.az[i] * p.z[i]) / r;
    const double ratio = gr / (-r * (n - 1.0) / n);
    sum += ratio, sum2 += ratio * ratio, ++count;
  }
  const double mean = sum / count;
  const double sd = std::sqrt(sum2 / count - mean * mean);
  INFO(std::setprecision(6) << "mean g_r/analytic = " << mean << ", sd = " << sd << " over " << count << " particles; E_pot = " << e_pot);
  // Each particle's radial field has a Poisson scatter sd (measured ~0.1 for N = 4000); the mean of `count`
  // roughly independent values is within 4 sd/sqrt(count) of 1 (plus the large-scale density fluctuations
  // of a random sphere, of the same order).
  CHECK(std::abs(mean - 1.0) < 4.0 * sd / std::sqrt(count) + 0.01);
  CHECK(sd < 0.3);
  // E_pot of N random points: −(3/5)(1 − 1/N) on average; pair-sum fluctuations below 1/sqrt(N) ~ 1.6%
  // softening (ε = 0.02) raises it by ~ ε² terms (< 0.1%).
  // (measured: −0.59867 against −0.59985 for this seed).
  CHECK(e_pot == Approx(-0.6 * (n - 1.0) / n).epsilon(0.016));
}

TEST_CASE("direct gravity: bad combinations are configuration errors", "[gravity_direct]") {
  CHECK_THROWS_AS(make_direct({{"softening_mode", std::string("smoothing_length")}, {"softening", 0.1}}), ConfigError);
  CHECK_THROWS_AS(make_direct({{"softening_factor", 2.0}}), ConfigError);
  CHECK_NOTHROW(make_direct({{"softening_mode", std::string("smoothing_length")}, {"softening_factor", 2.0}}));
}

TEST_CASE("direct gravity: the time step (2 eta eps / |g|)^(1/2) over every particle, on by default",
          "[gravity_direct]") {
  State s;
  random_sphere(s.particles, 200, 3);
  DirectGravity g = make_direct({});
  g.setup(s);
  g.accelerations(s);
  // The criterion by hand from the accelerations it added (they started at 0): eta = 0.025, eps = 0.01.
  double g_max = 0;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    g_max = std::max(g_max, std::sqrt(s.particles.ax[i] * s.particles.ax[i] + s.particles.ay[i] * s.particles.ay[i] +
                                      s.particles.az[i] * s.particles.az[i]));
  CHECK(g.dt_limit(s) == Approx(std::sqrt(2 * 0.025 * 0.01 / g_max)).epsilon(1e-12));

  // smoothing_length mode: eps_i = factor * h_i, the smallest (2 eta eps_i / |g_i|)^(1/2) limits.
  State s2;
  random_sphere(s2.particles, 200, 3);
  DirectGravity byh = make_direct({{"softening_mode", std::string("smoothing_length")}, {"softening_factor", 1.5},
                                   {"dt_accuracy", 0.01}});
  byh.setup(s2);
  byh.accelerations(s2);
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s2.particles.size(); ++i) {
    const auto& p = s2.particles;
    const double a = std::sqrt(p.ax[i] * p.ax[i] + p.ay[i] * p.ay[i] + p.az[i] * p.az[i]);
    dt = std::min(dt, std::sqrt(2 * 0.01 * 1.5 * p.h[i] / a));
  }
  CHECK(byh.dt_limit(s2) == Approx(dt).epsilon(1e-12));

  // dt_accuracy: 0 switches it off.
  State s3;
  random_sphere(s3.particles, 200, 3);
  DirectGravity off = make_direct({{"dt_accuracy", 0.0}});
  off.setup(s3);
  off.accelerations(s3);
  CHECK(std::isinf(off.dt_limit(s3)));
}

TEST_CASE("direct gravity: the time step counts the other particle types, with their own softening",
          "[gravity_direct]") {
  State s;
  random_sphere(s.particles, 100, 5);
  // A light sink close to a gas particle: its own softening (h = 0.001) and the gas particle's pull set the limit.
  ParticleSet& sinks = s.particles.of(ParticleType::Sink);
  sinks.resize(1);
  sinks.id[0] = 1000;
  sinks.x[0] = s.particles.x[0] + 0.003;
  sinks.y[0] = s.particles.y[0];
  sinks.z[0] = s.particles.z[0];
  sinks.m[0] = 1e-3;  // light: it hardly changes the gas particle's acceleration
  sinks.h[0] = 0.001;
  DirectGravity g = make_direct({{"softening_mode", std::string("smoothing_length")}});
  g.setup(s);
  g.accelerations(s);
  const double a_sink = std::sqrt(sinks.ax[0] * sinks.ax[0] + sinks.ay[0] * sinks.ay[0] + sinks.az[0] * sinks.az[0]);
  double dt = std::sqrt(2 * 0.025 * 0.001 / a_sink);
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const auto& p = s.particles;
    const double a = std::sqrt(p.ax[i] * p.ax[i] + p.ay[i] * p.ay[i] + p.az[i] * p.az[i]);
    dt = std::min(dt, std::sqrt(2 * 0.025 * p.h[i] / a));
  }
  CHECK(g.dt_limit(s) == Approx(dt).epsilon(1e-12));
  CHECK(g.dt_limit(s) == Approx(std::sqrt(2 * 0.025 * 0.001 / a_sink)).epsilon(1e-12));  // the sink's limits
}

// Individual time steps: an evaluation for ~20% of the particles gives them the full evaluation's a
// and phi bit for bit (each row is the same sum over every source in the same order, whichever rows
// are computed) and leaves the others' a and phi bit for bit as they were; the per-particle limits'
// minimum is dt_limit exactly (the criterion is monotone in |g|/eps).
TEST_CASE("direct gravity: individual time steps: active particles get the full evaluation's a and phi, bit for bit",
          "[gravity_direct]") {
  for (const std::string mode : {"fixed", "smoothing_length"}) {
    INFO("softening_mode " << mode);
    DirectGravity g = make_direct({{"softening_mode", mode}});
    CHECK(g.supports_individual_steps());
    CHECK(testing::check_active_gravity(g, 3000, 17).problems() == "");
  }
}
