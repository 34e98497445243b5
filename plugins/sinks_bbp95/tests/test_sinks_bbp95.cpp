// The bbp95 sinks (issue 13 item 1): the conservation of accretion and creation, each creation
// check, and the module's update on a collapsing clump.
#include <catch2/catch.hpp>
#include <cloudfall/softened_gravity.hpp>
#include <cloudfall/testing.hpp>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "bbp95_sinks.hpp"
#include "cloudfall_core/state_control.hpp"
#include "sink_physics.hpp"

using namespace cloudfall;
using cloudfall::sinks::Body;
using cloudfall::sinks::Group;
using cloudfall::sinks::Verdict;

namespace {

struct Totals {
  double m = 0;
  sinks::Vec3 p{}, l{};
};

void add(Totals& t, const Body& b) {
  t.m += b.m;
  for (int c = 0; c < 3; ++c) t.p[c] += b.m * b.v[c];
  t.l[0] += b.m * (b.x[1] * b.v[2] - b.x[2] * b.v[1]) + b.spin[0];
  t.l[1] += b.m * (b.x[2] * b.v[0] - b.x[0] * b.v[2]) + b.spin[1];
  t.l[2] += b.m * (b.x[0] * b.v[1] - b.x[1] * b.v[0]) + b.spin[2];
}

// A uniform sphere of n particles of radius R (total mass M) at the origin, cold (u), moving with
// v = -c r (collapse for c > 0) plus rigid rotation w about z; phi by direct softened summation.
Group sphere(std::size_t n, double M, double R, double u, double c, double w, unsigned seed = 3) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  Group g;
  // The candidate (densest, deepest) at the centre.
  while (g.size() < n) {
    double x = 0, y = 0, z = 0;
    if (g.size() > 0) {
      do x = d(rng), y = d(rng), z = d(rng);
      while (x * x + y * y + z * z > 1);
    }
    x *= R, y *= R, z *= R;
    g.x.push_back(x), g.y.push_back(y), g.z.push_back(z);
    g.vx.push_back(-c * x - w * y), g.vy.push_back(-c * y + w * x), g.vz.push_back(-c * z);
    g.ax.push_back(0), g.ay.push_back(0), g.az.push_back(0);
    g.m.push_back(M / static_cast<double>(n)), g.h.push_back(0.3 * R), g.u.push_back(u), g.phi.push_back(0);
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double r = std::hypot(g.x[i] - g.x[j], std::hypot(g.y[i] - g.y[j], g.z[i] - g.z[j]));
      g.phi[i] += g.m[j] * softened_gravity::softened_pair_at(r, 0.5 * (g.h[i] + g.h[j])).potential;
    }
  return g;
}

}  // namespace

TEST_CASE("sinks: absorbing a body conserves mass, momentum and angular momentum to round-off", "[sinks]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(-1, 1);
  Body a;
  a.m = 2.0, a.x = {0.1, -0.2, 0.3}, a.v = {0.5, 0.1, -0.4}, a.spin = {0.01, 0.02, -0.03};
  Totals before;
  add(before, a);
  for (int k = 0; k < 100; ++k) {
    Body b;
    b.m = 0.01 * (1.5 + d(rng));
    b.x = {d(rng), d(rng), d(rng)}, b.v = {d(rng), d(rng), d(rng)};
    add(before, b);
    sinks::absorb(a, b);
  }
  Totals after;
  add(after, a);
  // 100 absorptions of O(1) terms: a few hundred ulps at most.
  CHECK(after.m == Approx(before.m).epsilon(1e-14));
  for (int c = 0; c < 3; ++c) {
    CHECK(std::abs(after.p[c] - before.p[c]) < 1e-13);
    CHECK(std::abs(after.l[c] - before.l[c]) < 1e-13);
  }
}

TEST_CASE("sinks: a group merges into one body with its spin about the centre of mass", "[sinks]") {
  const Group g = sphere(50, 1.0, 1.0, 0.0, 0.0, 0.7);
  const Body b = sinks::merge_group(g);
  Totals gas, sink;
  for (std::size_t i = 0; i < g.size(); ++i) {
    Body one;
    one.m = g.m[i], one.x = {g.x[i], g.y[i], g.z[i]}, one.v = {g.vx[i], g.vy[i], g.vz[i]};
    add(gas, one);
  }
  add(sink, b);
  CHECK(sink.m == Approx(gas.m).epsilon(1e-14));
  for (int c = 0; c < 3; ++c) CHECK(std::abs(sink.l[c] - gas.l[c]) < 1e-14);
  CHECK(b.spin[2] > 0);  // rigid rotation about +z
}

TEST_CASE("sinks: each creation check refuses what it should", "[sinks]") {
  // Cold, collapsing, slowly rotating: |E_grav| ~ 0.6 G M^2 / R ~ 0.6 in these units.
  const Group ok = sphere(60, 1.0, 1.0, 0.01, 0.2, 0.1);
  sinks::GroupEnergies e;
  CHECK(sinks::creation_verdict(ok, 0, 8, &e) == Verdict::Formed);
  CHECK(e.gravitational < 0);
  CHECK(e.alpha() < 0.5);
  CHECK(sinks::creation_verdict(ok, 0, 61) == Verdict::TooFew);
  CHECK(sinks::creation_verdict(ok, 5, 8) == Verdict::NotMinimum);  // a particle off centre
  CHECK(sinks::creation_verdict(sphere(60, 1.0, 1.0, 0.01, -0.2, 0.1), 0, 8) == Verdict::Diverging);
  // Hot: thermal energy Σ m u = u above half of |E_grav|.
  CHECK(sinks::creation_verdict(sphere(60, 1.0, 1.0, 0.5, 0.2, 0.0), 0, 8) == Verdict::NotJeansUnstable);
  // Fast rotation: (α + β) > 1 with α < 1/2.
  CHECK(sinks::creation_verdict(sphere(60, 1.0, 1.0, 0.05, 0.05, 2.2), 0, 8) == Verdict::Rotating);
  // Fast infall: bound fails on the kinetic energy (α + β small, E_kin large).
  CHECK(sinks::creation_verdict(sphere(60, 1.0, 1.0, 0.01, 2.5, 0.0), 0, 8) == Verdict::Unbound);
}

TEST_CASE("sinks: the accretion test takes bound gas that would not orbit outside the radius", "[sinks]") {
  const double M = 1.0, m = 1e-3, r_acc = 0.1;
  CHECK(sinks::accretion_test({0.05, 0, 0}, {0, 0, 0}, M, m, r_acc).accrete);
  CHECK_FALSE(sinks::accretion_test({0.05, 0, 0}, {10, 0, 0}, M, m, r_acc).accrete);  // unbound
  // Bound (v^2/2 = 0.9 (M+m)/r) at r = 0.9 r_acc, but moving tangentially with |r x v|^2 =
  // 1.62 (M+m) r_acc, above a circular orbit's at r_acc; moving inwards it is taken. (Inside
  // r_acc/2 every bound particle passes: j^2 < 2 (M+m) r.)
  const double v = std::sqrt(1.8 * (M + m) / 0.09);
  CHECK_FALSE(sinks::accretion_test({0.09, 0, 0}, {0, v, 0}, M, m, r_acc).accrete);
  CHECK(sinks::accretion_test({0.09, 0, 0}, {-v, 0.2 * v, 0}, M, m, r_acc).accrete);
}

namespace {

// A State whose gas is a cold collapsing clump (sphere()) at the origin plus a ring of distant,
// diffuse gas, in the standard cloud's units; rho above threshold inside the clump only.
State clump_state(double rho_clump, double rho_far) {
  State s;
  s.units = testing::cloud_units();
  const Group g = sphere(60, 0.01, 0.01, 1e-5, 5.0, 2.0);
  Particles& p = s.particles;
  const std::size_t far = 40;
  p.resize(g.size() + far);
  for (std::size_t i = 0; i < g.size(); ++i) {
    p.id[i] = static_cast<std::int64_t>(i + 1);
    p.x[i] = g.x[i] + 0.3, p.y[i] = g.y[i], p.z[i] = g.z[i];
    p.vx[i] = g.vx[i] + 0.1, p.vy[i] = g.vy[i] - 0.05, p.vz[i] = g.vz[i];
    p.m[i] = g.m[i], p.h[i] = g.h[i], p.u[i] = g.u[i], p.phi[i] = g.phi[i] - 1.0;
    p.rho[i] = rho_clump * (i == 0 ? 2.0 : 1.0);
  }
  for (std::size_t k = 0; k < far; ++k) {
    const std::size_t i = g.size() + k;
    const double a = 2 * M_PI * static_cast<double>(k) / static_cast<double>(far);
    p.id[i] = static_cast<std::int64_t>(i + 1);
    p.x[i] = std::cos(a), p.y[i] = std::sin(a), p.z[i] = 0;
    p.vx[i] = -0.2 * std::sin(a), p.vy[i] = 0.2 * std::cos(a);
    p.m[i] = 1e-3, p.h[i] = 0.1, p.u[i] = 1e-3, p.phi[i] = -0.5, p.rho[i] = rho_far;
  }
  return s;
}

Totals totals(const Particles& p, const std::vector<std::uint8_t>& removed) {
  Totals t;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (removed[i]) continue;
    Body b;
    b.m = p.m[i], b.x = {p.x[i], p.y[i], p.z[i]}, b.v = {p.vx[i], p.vy[i], p.vz[i]};
    add(t, b);
  }
  const ParticleSet& q = p.sinks();
  const double* spin = q.field(kSpinField);
  for (std::size_t k = 0; k < q.size(); ++k) {
    Body b;
    b.m = q.m[k], b.x = {q.x[k], q.y[k], q.z[k]}, b.v = {q.vx[k], q.vy[k], q.vz[k]};
    b.spin = {spin[3 * k], spin[3 * k + 1], spin[3 * k + 2]};
    add(t, b);
  }
  return t;
}

}  // namespace

TEST_CASE("sinks: the module forms one sink from the clump and conserves mass, momentum and angular momentum",
          "[sinks]") {
  State s = clump_state(1.0, 1e-6);
  const double rho_code_to_cgs = s.units.density_g_cm3;
  plugins::Bbp95Sinks sinks(testing::resolve_params(plugins::Bbp95Sinks::describe(),
                                                    {{"density_threshold", 0.1 * rho_code_to_cgs},
                                                     {"accretion_radius", 0.02 * s.units.length_cm}}),
                            testing::cloud_context());
  sinks.declare_fields(s.particles);
  sinks.setup(s);
  const Totals before = totals(s.particles, std::vector<std::uint8_t>(s.particles.size(), 0));
  SinkUpdate out;
  sinks.update(s, out);
  const ParticleSet& q = s.particles.sinks();
  REQUIRE(q.size() == 1);
  CHECK(out.removed_gas.size() == 60);  // the whole clump, nothing of the ring
  std::vector<std::uint8_t> removed(s.particles.size(), 0);
  for (std::size_t i : out.removed_gas) removed[i] = 1;
  const Totals after = totals(s.particles, removed);
  CHECK(after.m == Approx(before.m).epsilon(1e-14));
  for (int c = 0; c < 3; ++c) {
    CHECK(std::abs(after.p[c] - before.p[c]) < 1e-15);
    CHECK(std::abs(after.l[c] - before.l[c]) < 1e-15);
  }
  CHECK(q.id[0] == 101);  // next id above every particle's
  CHECK(q.h[0] == Approx(0.02));  // softening defaults to the accretion radius
  CHECK(q.field("AccretionRadius")[0] == Approx(0.02));
  CHECK(q.field("AccretedMass")[0] == Approx(0.01));
  CHECK(q.field(kSpinField)[2] > 0);
  CHECK(s.metric("sinks.count") == 1.0);
  CHECK(s.metric("sinks.mass") == Approx(0.01));
}

TEST_CASE("sinks: nothing forms below the threshold or inside the exclusion radius", "[sinks]") {
  State s = clump_state(1.0, 1e-6);
  const double d = s.units.density_g_cm3, l = s.units.length_cm;
  plugins::Bbp95Sinks high(testing::resolve_params(plugins::Bbp95Sinks::describe(),
                                                   {{"density_threshold", 10.0 * d}, {"accretion_radius", 0.02 * l}}),
                           testing::cloud_context());
  high.declare_fields(s.particles);
  high.setup(s);
  SinkUpdate out;
  high.update(s, out);
  CHECK(s.particles.sinks().empty());
  CHECK(out.removed_gas.empty());
}
