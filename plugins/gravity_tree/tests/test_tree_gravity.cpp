// Tests of the tree gravity: against `direct` (created by name, as in a run) with the same fixed softening
// on a uniform sphere, a Maclaurin disk and a mixed set of gas and sinks; momentum; bit-identity at 1 and 2
// threads; the adaptive-softening correction terms against a finite-difference gradient of the potential
// energy; the configuration; a small end-to-end run.
#include <catch2/catch.hpp>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <random>
#include <string>
#include <vector>

#include <cloudfall/softened_gravity.hpp>
#include <cloudfall/testing.hpp>

#include "cloudfall_core/plugin_manager.hpp"
#include "tree_gravity.hpp"
#include "tree_walk.hpp"
#include "validation_support.hpp"
#include "active_selection.hpp"
#include "gravity_reference.hpp"

using namespace cloudfall;
using cloudfall::plugins::TreeGravity;
namespace sg = cloudfall::softened_gravity;
namespace tg = cloudfall::tree_gravity;

namespace {

double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

void clear_accelerations(ParticleSet& p) {
  std::fill(p.ax.begin(), p.ax.end(), 0.0);
  std::fill(p.ay.begin(), p.ay.end(), 0.0);
  std::fill(p.az.begin(), p.az.end(), 0.0);
  std::fill(p.phi.begin(), p.phi.end(), 0.0);
}

// N equal-mass particles, total mass 1, uniformly at random in the unit sphere.
void random_sphere(ParticleSet& p, std::size_t n, unsigned seed, double mass = 1.0) {
  std::mt19937_64 g(seed);
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double x, y, z;
    do {
      x = 2 * uniform01(g) - 1, y = 2 * uniform01(g) - 1, z = 2 * uniform01(g) - 1;
    } while (x * x + y * y + z * z > 1);
    p.id[i] = static_cast<std::int64_t>(i);
    p.x[i] = x, p.y[i] = y, p.z[i] = z;
    p.m[i] = mass / n;
    p.h[i] = 0.05;
  }
  clear_accelerations(p);
}

// A Maclaurin disk of radius 1 and mass 1: surface density ∝ (1 − R²)^½, so the mass inside R is
// 1 − (1 − R²)^(3/2); thickness ±0.01 (uniform).
void maclaurin_disk(ParticleSet& p, std::size_t n, unsigned seed) {
  std::mt19937_64 g(seed);
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double R = std::sqrt(1.0 - std::pow(1.0 - uniform01(g), 2.0 / 3.0));
    const double a = 2 * M_PI * uniform01(g);
    p.id[i] = static_cast<std::int64_t>(i);
    p.x[i] = R * std::cos(a), p.y[i] = R * std::sin(a), p.z[i] = 0.02 * (uniform01(g) - 0.5);
    p.m[i] = 1.0 / n;
    p.h[i] = 0.05;
  }
  clear_accelerations(p);
}

TreeGravity make_tree(std::initializer_list<std::pair<std::string, ParamValue>> given) {
  return TreeGravity(testing::resolve_params(TreeGravity::describe(), given), RunContext{});
}

// `direct`, created by name through the plugin manager (a plugin never compiles another's sources).
struct DirectByName {
  explicit DirectByName(std::initializer_list<std::pair<std::string, ParamValue>> given)
      : plugins(core::PluginManager::search_path({}, {})),
        gravity(plugins.create<Gravity>("direct", testing::resolve_params(plugins.describe("gravity", "direct"), given),
                                        RunContext{})) {}
  core::PluginManager plugins;  // declared first: outlives the module
  core::ModuleHandle<Gravity> gravity;
};

struct Errors {
  double median = 0, p99 = 0, max = 0, phi_median = 0, phi_max = 0;
};

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// Relative force errors |a − a_ref| / |a_ref| and potential errors |φ − φ_ref| / |φ_ref| of every particle.
void add_errors(const ParticleSet& t, const ParticleSet& d, std::vector<double>& ef, std::vector<double>& ep) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double ex = t.ax[i] - d.ax[i], ey = t.ay[i] - d.ay[i], ez = t.az[i] - d.az[i];
    ef.push_back(std::sqrt((ex * ex + ey * ey + ez * ez) / (d.ax[i] * d.ax[i] + d.ay[i] * d.ay[i] + d.az[i] * d.az[i])));
    ep.push_back(std::abs(t.phi[i] - d.phi[i]) / std::abs(d.phi[i]));
  }
}

Errors summary(const std::vector<double>& ef, const std::vector<double>& ep) {
  return {quantile(ef, 0.5), quantile(ef, 0.99), *std::max_element(ef.begin(), ef.end()), quantile(ep, 0.5),
          *std::max_element(ep.begin(), ep.end())};
}

// Tree (at the given parameters) against direct with the same fixed softening.
Errors tree_vs_direct(const State& initial, std::initializer_list<std::pair<std::string, ParamValue>> tree_params,
                      double softening) {
  State a = initial, b = initial;
  TreeGravity tree = make_tree(tree_params);
  tree.setup(a);
  tree.accelerations(a);
  DirectByName direct({{"softening", softening}});
  direct.gravity->setup(b);
  direct.gravity->accelerations(b);
  std::vector<double> ef, ep;
  add_errors(a.particles, b.particles, ef, ep);
  for (ParticleType t : all_particle_types)
    if (t != ParticleType::Gas) add_errors(a.particles.of(t), b.particles.of(t), ef, ep);
  return summary(ef, ep);
}

}  // namespace

// Tolerances. The quadrupole truncation of an accepted node is of order θ⁴ of its share of the force
// (gravity.md §5). At the default θ = 0.35 the benchmark measures, at N = 32k, a median relative force
// error of 1.6e-4 (uniform sphere) and 3.6e-4 (Maclaurin disk), 99th percentiles 9e-4 and 2.2e-3. The
// bounds here are the goals (median 5e-4, 99th percentile 5e-3), on 4000 particles (printed); the
// potential, an integral of the force, is an order of magnitude more accurate.
TEST_CASE("tree gravity: uniform sphere and Maclaurin disk against direct, fixed softening", "[gravity_tree]") {
  State sphere, disk;
  random_sphere(sphere.particles, 4000, 2026);
  maclaurin_disk(disk.particles, 4000, 7);
  for (const auto* s : {&sphere, &disk}) {
    const Errors e = tree_vs_direct(*s, {{"softening", 0.01}}, 0.01);
    INFO((s == &sphere ? "sphere" : "disk") << ": force median " << e.median << ", p99 " << e.p99 << ", max " << e.max
                                            << "; potential median " << e.phi_median << ", max " << e.phi_max);
    CHECK(e.median < 5e-4);
    CHECK(e.p99 < 5e-3);
    CHECK(e.phi_median < 1e-4);
    CHECK(e.phi_max < 2e-3);
  }
}

// The relative criterion (`opening: relative`): the first evaluation is geometric, the second opens
// nodes by the first's accelerations. Against direct, the goals at its default alpha = 0.004 (the
// benchmark measures at N = 32k median 4.1e-4 on the sphere, 1.4e-4 on the disk; here, at N = 4000,
// 2.6e-4 and 8.9e-5, 99th percentiles 1.1e-3 and 5.5e-4); fewer interactions
// than the geometric criterion on the sphere; and a module restored from the first evaluation's saved
// state makes the second evaluation bit for bit (checkpoints).
TEST_CASE("tree gravity: relative criterion: accuracy against direct, fewer interactions, state round trip",
          "[gravity_tree]") {
  State sphere, disk;
  random_sphere(sphere.particles, 4000, 2026);
  maclaurin_disk(disk.particles, 4000, 7);
  for (const auto* initial : {&sphere, &disk}) {
    State a = *initial, b = *initial, c = *initial;
    TreeGravity tree = make_tree({{"softening", 0.01}, {"opening", ParamValue(std::string("relative"))}});
    tree.setup(a);
    tree.accelerations(a);
    const double n_geometric = tree.solver().stats().node_interactions + tree.solver().stats().pair_interactions;
    REQUIRE_FALSE(tree.solver().stats().relative);
    ModuleState saved;
    tree.save_state(saved);
    clear_accelerations(a.particles);
    tree.accelerations(a);
    REQUIRE(tree.solver().stats().relative);
    const double n_relative = tree.solver().stats().node_interactions + tree.solver().stats().pair_interactions;
    DirectByName direct({{"softening", 0.01}});
    direct.gravity->setup(b);
    direct.gravity->accelerations(b);
    std::vector<double> ef, ep;
    add_errors(a.particles, b.particles, ef, ep);
    const Errors e = summary(ef, ep);
    const bool is_sphere = initial == &sphere;
    INFO((is_sphere ? "sphere" : "disk") << ": force median " << e.median << ", p99 " << e.p99 << "; interactions "
                                         << n_relative / 4000 << " (geometric " << n_geometric / 4000 << ")");
    CHECK(e.median < 5e-4);
    CHECK(e.p99 < 5e-3);
    CHECK(e.phi_median < 1e-4);
    // Fewer interactions on the sphere (measured 717 against 781 per particle at this N; the saving grows
    // with N: 1330 against 2180 at N = 1e5, cf_bench_tree_gravity).
    if (is_sphere) CHECK(n_relative < n_geometric);
    // A fresh module restored from the state after the first evaluation makes the same second one.
    TreeGravity restored = make_tree({{"softening", 0.01}, {"opening", ParamValue(std::string("relative"))}});
    restored.setup(c);
    restored.restore_state(saved);
    restored.accelerations(c);
    CHECK(std::memcmp(a.particles.ax.data(), c.particles.ax.data(), a.particles.size() * sizeof(double)) == 0);
    CHECK(std::memcmp(a.particles.phi.data(), c.particles.phi.data(), a.particles.size() * sizeof(double)) == 0);
  }
}

TEST_CASE("tree gravity: opening angle 0 is direct summation to round-off", "[gravity_tree]") {
  State s;
  random_sphere(s.particles, 1500, 5);
  const Errors e = tree_vs_direct(s, {{"softening", 0.05}, {"opening_angle", 0.0}}, 0.05);
  INFO("force max " << e.max << ", potential max " << e.phi_max);
  // Same pair kernel, sums in another order: a few ulp per term, ~1e-15 over 1500 terms.
  CHECK(e.max < 1e-12);
  CHECK(e.phi_max < 1e-12);
}

TEST_CASE("tree gravity: gas and sinks: force on every massive type, against direct", "[gravity_tree]") {
  State s;
  random_sphere(s.particles, 3000, 11, 0.8);
  ParticleSet& sinks = s.particles.of(ParticleType::Sink);
  random_sphere(sinks, 40, 12, 0.2);  // 40 sinks of 5e-3 each (17 times a gas particle)
  for (std::size_t i = 0; i < sinks.size(); ++i) {
    sinks.id[i] = 10000 + static_cast<std::int64_t>(i);
    sinks.x[i] *= 0.5, sinks.y[i] *= 0.5, sinks.z[i] *= 0.5;
  }
  // The sinks' own h (0.05) against the gas's 0.02: both modules soften each pair at (eps_i + eps_j)/2.
  const Errors e = tree_vs_direct(s, {{"softening", 0.02}}, 0.02);
  INFO("force median " << e.median << ", p99 " << e.p99 << "; potential median " << e.phi_median);
  CHECK(e.median < 5e-4);
  CHECK(e.p99 < 5e-3);
  CHECK(e.phi_median < 1e-4);
}

// Sinks of three softening lengths (0.005, 0.02, 0.08; gas 0.01) in a fixed-softening run: every pair
// at eps_ij = (eps_i + eps_j)/2, as `direct` does it. At theta = 0 every pair is exact: the brute-force
// sum to round-off (1e-12 of each row's scale, as in direct's test) and Σ m a to round-off; at the
// default theta, `direct` within the accuracy goals, for the sinks too.
TEST_CASE("tree gravity: gas and sinks of different softenings: brute force at theta 0, direct at the default",
          "[gravity_tree]") {
  State s;
  testing::gas_with_sinks(s.particles, 3000, 13);
  const auto eps_of = [&](ParticleType t, std::size_t i) { return t == ParticleType::Gas ? 0.01 : s.particles.sinks().h[i]; };
  {
    State a = s;
    TreeGravity g = make_tree({{"softening", 0.01}, {"opening_angle", 0.0}});
    g.setup(a);
    g.accelerations(a);
    const testing::ReferenceField ref =
        testing::reference_sum(testing::reference_points(a.particles, eps_of), testing::mean_softening);
    const auto gas = testing::reference_deviation(ref, 0, a.particles);
    const auto sinks = testing::reference_deviation(ref, 3000, a.particles.sinks());
    INFO("theta 0: gas " << gas.force << " / " << gas.potential << ", sinks " << sinks.force << " / " << sinks.potential);
    CHECK(std::max(gas.force, gas.potential) < 1e-12);
    CHECK(std::max(sinks.force, sinks.potential) < 1e-12);
    const double rel = testing::relative_momentum_change(a.particles);
    INFO("|sum m a| / sum m|a| = " << rel);
    CHECK(rel < 1e-14);
  }
  const Errors e = tree_vs_direct(s, {{"softening", 0.01}}, 0.01);
  State a = s, b = s;
  TreeGravity tree = make_tree({{"softening", 0.01}});
  tree.setup(a);
  tree.accelerations(a);
  DirectByName direct({{"softening", 0.01}});
  direct.gravity->setup(b);
  direct.gravity->accelerations(b);
  std::vector<double> ef, ep;
  add_errors(a.particles.sinks(), b.particles.sinks(), ef, ep);
  const double sink_max = *std::max_element(ef.begin(), ef.end());
  INFO("default theta: median " << e.median << ", p99 " << e.p99 << "; sinks' largest " << sink_max);
  CHECK(e.median < 5e-4);
  CHECK(e.p99 < 5e-3);
  CHECK(sink_max < 5e-3);
}

// Adaptive softening: a sink softens with its own h, the pair kernel is the mean of the two kernels
// (gravity.md §5.3), and the correction terms are between gas particles only, so a sink's row is
// Σ_j m_j ½[F(r, eps_s) + F(r, eps_j)] d and every potential Σ_j m_j ½[phi(r, eps_i) + phi(r, eps_j)]:
// at theta = 0 the brute-force sums to round-off.
TEST_CASE("tree gravity: adaptive softening: the sinks' rows against a brute-force sum", "[gravity_tree]") {
  State s;
  testing::gas_with_sinks(s.particles, 2000, 17);
  Particles& p = s.particles;
  p.rho.assign(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) p.rho[i] = p.m[i] * std::pow(1.2 / p.h[i], 3);  // h = 1.2 (m/rho)^(1/3)
  TreeGravity g = make_tree({{"softening", ParamValue(std::string("adaptive"))}, {"opening_angle", 0.0}});
  g.setup(s);
  g.accelerations(s);
  const auto eps_of = [&](ParticleType t, std::size_t i) { return p.of(t).h[i]; };
  const testing::ReferenceField ref = testing::reference_sum(testing::reference_points(p, eps_of), testing::mean_kernel);
  const auto sinks = testing::reference_deviation(ref, 2000, p.sinks());
  // The gas's potential has no correction term either (its force does).
  const double gas_phi = testing::reference_deviation(ref, 0, p).potential;
  INFO("sinks: force " << sinks.force << ", potential " << sinks.potential << "; gas potential " << gas_phi);
  CHECK(sinks.force < 1e-12);
  CHECK(sinks.potential < 1e-12);
  CHECK(gas_phi < 1e-12);
}

// The multipole of node A acting on group B is not the mirror of B's on A (different expansions, and
// a node accepted for one group may be opened for another), so Σ m a is not zero to round-off: it is the
// mass-weighted sum of the force errors, which partly cancel. Measured |Σ m a| / Σ m|a| = 5e-6 at θ = 0.5
// and ~1e-6 at the default 0.35 for 4000 particles (printed); θ = 0 (all pairs exact and symmetric): 7e-18.
TEST_CASE("tree gravity: momentum: sum of m a relative to sum of m |a|", "[gravity_tree]") {
  auto relative = [](const ParticleSet& p) {
    double sx = 0, sy = 0, sz = 0, scale = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      sx += p.m[i] * p.ax[i], sy += p.m[i] * p.ay[i], sz += p.m[i] * p.az[i];
      scale += p.m[i] * std::sqrt(p.ax[i] * p.ax[i] + p.ay[i] * p.ay[i] + p.az[i] * p.az[i]);
    }
    return std::sqrt(sx * sx + sy * sy + sz * sz) / scale;
  };
  for (double theta : {0.5, 0.35, 0.0}) {
    State s;
    random_sphere(s.particles, 4000, 3);
    for (std::size_t i = 0; i < s.particles.size(); ++i) s.particles.m[i] *= 0.5 + (i % 7) / 7.0;  // unequal
    TreeGravity g = make_tree({{"softening", 0.02}, {"opening_angle", theta}});
    g.setup(s);
    g.accelerations(s);
    const double rel = relative(s.particles);
    INFO("theta " << theta << ": |sum m a| / sum m|a| = " << rel);
    CHECK(rel < (theta > 0 ? 1e-4 : 1e-14));
  }
}

TEST_CASE("tree gravity: bit-identical at 1 and 2 threads", "[gravity_tree]") {
  for (const std::string soft : {"fixed", "adaptive", "fixed, relative", "adaptive, relative"}) {
    const bool relative = soft.find("relative") != std::string::npos;
    State base;
    random_sphere(base.particles, 5000, 21);
    base.particles.rho.assign(base.particles.size(), 0.0);
    for (std::size_t i = 0; i < base.particles.size(); ++i) {
      base.particles.h[i] = 0.03 + 0.04 * std::abs(base.particles.x[i]);
      base.particles.rho[i] = base.particles.m[i] * std::pow(1.2 / base.particles.h[i], 3);
    }
    std::vector<State> out;
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      State s = base;
      const ParamValue opening(std::string(relative ? "relative" : "geometric"));
      TreeGravity g = soft.rfind("fixed", 0) == 0
                          ? make_tree({{"softening", 0.01}, {"opening", opening}})
                          : make_tree({{"softening", ParamValue(std::string("adaptive"))}, {"opening", opening}});
      g.setup(s);
      g.accelerations(s);  // geometric (no accelerations yet)
      clear_accelerations(s.particles);
      g.accelerations(s);  // relative: from the first evaluation's accelerations
      out.push_back(s);
    }
    omp_set_num_threads(2);
    const Particles &a = out[0].particles, &b = out[1].particles;
    INFO(soft);
    CHECK(std::memcmp(a.ax.data(), b.ax.data(), a.size() * sizeof(double)) == 0);
    CHECK(std::memcmp(a.ay.data(), b.ay.data(), a.size() * sizeof(double)) == 0);
    CHECK(std::memcmp(a.az.data(), b.az.data(), a.size() * sizeof(double)) == 0);
    CHECK(std::memcmp(a.phi.data(), b.phi.data(), a.size() * sizeof(double)) == 0);
  }
}

namespace {

// A small clustered gas set with h_i = η (m_i/ρ_i)^(1/3) solved exactly (Newton, to round-off): the
// state the adaptive correction terms assume.
struct AdaptiveSet {
  std::vector<double> x, y, z, m, h, rho;
  double eta = 1.2;

  std::size_t size() const { return x.size(); }

  double density(std::size_t i, double hi, double* drho_dh) const {
    double rho = 0, d = 0;
    for (std::size_t j = 0; j < size(); ++j) {
      const double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const sg::KernelTerms k = sg::m4_kernel_terms(r / hi, 1.0 / hi);
      rho += m[j] * k.w;
      d += m[j] * k.dw_deps;
    }
    *drho_dh = d;
    return rho;
  }

  void solve_h() {
    h.resize(size());
    rho.resize(size());
    for (std::size_t i = 0; i < size(); ++i) {
      double hi = h[i] > 0 ? h[i] : 0.1;
      for (int it = 0; it < 100; ++it) {  // f(h) = ρ(h) − m (η/h)³ = 0
        double drho;
        const double r = density(i, hi, &drho);
        const double target = m[i] * std::pow(eta / hi, 3);
        const double f = r - target, df = drho + 3 * target / hi;
        const double step = f / df;
        hi -= step;
        if (std::abs(step) < 1e-15 * hi) break;
      }
      double drho;
      h[i] = hi;
      rho[i] = density(i, hi, &drho);
    }
  }

  // E = ½ Σ_i m_i Σ_{j≠i} m_j ½[φ(r, h_i) + φ(r, h_j)] (G = 1).
  double energy() const {
    double e = 0;
    for (std::size_t i = 0; i < size(); ++i)
      for (std::size_t j = 0; j < size(); ++j) {
        if (i == j) continue;
        const double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
        const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
        e += 0.5 * m[i] * m[j] * 0.5 * (sg::softened_pair_at(r, h[i]).potential + sg::softened_pair_at(r, h[j]).potential);
      }
    return e;
  }
};

}  // namespace

// The strongest check of the Price & Monaghan terms: with h following ρ, the force must be −∇E of the
// potential energy the run reports (½ Σ m φ). Central differences of E with step δ = 1e-5 h: truncation
// ~ (δ/h)² ~ 1e-10 relative, rounding ~ 1e-16 |E| / (δ |∂E/∂x|) ~ 1e-9; tolerance 1e-6 of |a|. Without the
// correction term the force differs from −∇E by a few per cent here (also checked, so the test has teeth).
TEST_CASE("tree gravity: adaptive softening: force is minus the gradient of the potential energy", "[gravity_tree]") {
  AdaptiveSet set;
  std::mt19937_64 gen(99);
  const std::size_t n = 150;
  for (std::size_t i = 0; i < n; ++i) {  // a centrally concentrated cloud: h varies by a factor of several
    double x, y, z;
    do {
      x = 2 * uniform01(gen) - 1, y = 2 * uniform01(gen) - 1, z = 2 * uniform01(gen) - 1;
    } while (x * x + y * y + z * z > 1);
    const double s = std::pow(x * x + y * y + z * z, 0.5);
    set.x.push_back(x * s), set.y.push_back(y * s), set.z.push_back(z * s);
    set.m.push_back((1.0 + 0.5 * (i % 3)) / n);
  }
  set.solve_h();
  State s;
  Particles& p = s.particles;
  p.resize(n);
  p.x = set.x, p.y = set.y, p.z = set.z, p.m = set.m, p.h = set.h, p.rho = set.rho;
  for (std::size_t i = 0; i < n; ++i) p.id[i] = static_cast<std::int64_t>(i);
  clear_accelerations(p);
  // θ = 0: every pair exact, so that the only difference from −∇E could be the correction terms.
  TreeGravity g = make_tree({{"softening", ParamValue(std::string("adaptive"))}, {"opening_angle", 0.0}});
  g.setup(s);
  g.accelerations(s);
  const std::vector<double> zo = g.solver().zeta_over_omega();
  double e_phi = 0;
  for (std::size_t i = 0; i < n; ++i) e_phi += 0.5 * p.m[i] * p.phi[i];
  CHECK(e_phi == Approx(set.energy()).epsilon(1e-13));

  double worst = 0, worst_uncorrected = 0;
  for (std::size_t k : {std::size_t(0), std::size_t(17), std::size_t(60), std::size_t(149)}) {
    double fd[3];
    std::vector<double> AdaptiveSet::*axis[3] = {&AdaptiveSet::x, &AdaptiveSet::y, &AdaptiveSet::z};
    for (int d = 0; d < 3; ++d) {
      const double delta = 1e-5 * set.h[k];
      AdaptiveSet plus = set, minus = set;
      (plus.*axis[d])[k] += delta;
      (minus.*axis[d])[k] -= delta;
      plus.solve_h();
      minus.solve_h();
      fd[d] = -(plus.energy() - minus.energy()) / (2 * delta) / set.m[k];
    }
    // the force without the correction: ½ Σ m_j [F(r, h_k) + F(r, h_j)] d
    double u[3] = {0, 0, 0};
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = set.x[j] - set.x[k], dy = set.y[j] - set.y[k], dz = set.z[j] - set.z[k];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double f = 0.5 * (sg::softened_pair_at(r, set.h[k]).force + sg::softened_pair_at(r, set.h[j]).force);
      u[0] += set.m[j] * f * dx, u[1] += set.m[j] * f * dy, u[2] += set.m[j] * f * dz;
    }
    const double a[3] = {p.ax[k], p.ay[k], p.az[k]};
    const double norm = std::sqrt(fd[0] * fd[0] + fd[1] * fd[1] + fd[2] * fd[2]);
    double err = 0, err_u = 0;
    for (int d = 0; d < 3; ++d) {
      err = std::max(err, std::abs(a[d] - fd[d]) / norm);
      err_u = std::max(err_u, std::abs(u[d] - fd[d]) / norm);
    }
    INFO("particle " << k << ": h = " << set.h[k] << ", zeta/Omega = " << zo[k] << ": |a - (-grad E)| / |grad E| = "
                     << err << " (without the correction: " << err_u << ")");
    CHECK(err < 1e-6);
    worst = std::max(worst, err);
    worst_uncorrected = std::max(worst_uncorrected, err_u);
  }
  INFO("worst " << worst << ", without the correction " << worst_uncorrected);
  CHECK(worst_uncorrected > 100 * worst);
}

TEST_CASE("tree gravity: configuration: softening is a length or the word adaptive; clear errors", "[gravity_tree]") {
  CHECK(make_tree({}).options().softening == tg::Softening::Fixed);
  CHECK(make_tree({}).options().eps_fixed == 0.01);
  CHECK(make_tree({{"softening", 0.03}}).options().eps_fixed == 0.03);
  CHECK(make_tree({{"softening", ParamValue(std::string("adaptive"))}}).options().softening == tg::Softening::Adaptive);
  CHECK(make_tree({}).options().theta == 0.35);

  // adaptive without h or rho: an error naming the cause
  State s;
  random_sphere(s.particles, 100, 1);
  s.particles.rho.assign(100, 0.0);
  TreeGravity g = make_tree({{"softening", ParamValue(std::string("adaptive"))}});
  g.setup(s);
  CHECK_THROWS_WITH(g.accelerations(s), Catch::Contains("needs the gas density"));
  s.particles.h[3] = 0;
  CHECK_THROWS_WITH(g.accelerations(s), Catch::Contains("h > 0"));
}

// The host: the word and the default through the real config resolution, and a short run with adaptive
// SPH (softening defaults to adaptive, following hydro.smoothing) that completes.
TEST_CASE("tree gravity: a small run with adaptive SPH and tree gravity completes", "[gravity_tree]") {
  const std::string out = validation::run_config("plugins/gravity_tree/tests/adaptive_collapse.yaml", "tree_adaptive");
  const auto stats = validation::read_stats(out);
  REQUIRE(stats.count("e_tot"));
  const auto& e = stats.at("e_tot");
  REQUIRE(e.size() > 5);
  const double drift = std::abs(e.back() - e.front()) / std::abs(e.front());
  INFO("relative energy change " << drift << " over " << e.size() << " rows");
  CHECK(drift < 1e-2);
  std::ifstream resolved(out + "/config.resolved.yaml");
  std::stringstream ss;
  ss << resolved.rdbuf();
  const std::string text = ss.str();
  const std::string gravity = text.substr(text.find("gravity:"));
  CHECK((gravity.find("softening: adaptive") != std::string::npos ||
         gravity.find("softening: \"adaptive\"") != std::string::npos));
}

// `softening: adaptive` beside a global-h hydro: the correction terms assume h = eta (m/rho)^(1/3),
// which one h for all does not follow; the run says so once, in the log, and goes on.
TEST_CASE("tree gravity: adaptive softening with a global-h hydro is warned about", "[gravity_tree]") {
  const std::string out = validation::run_config(
      "plugins/gravity_tree/tests/adaptive_collapse.yaml", "tree_adaptive_global_h",
      "--set hydro.smoothing=global --set gravity.softening=adaptive --set run.max_steps=2");
  std::ifstream log(out + "/run.log");
  std::stringstream ss;
  ss << log.rdbuf();
  const std::string text = ss.str();
  INFO(text.substr(0, 2000));
  CHECK(text.find("every gas particle has the same h") != std::string::npos);
  CHECK(text.find("give gravity.softening a length") != std::string::npos);
}

// Individual time steps: the tree is built over every particle at the same positions, so each group,
// its lists and each point's sums are those of the full evaluation: the active particles' a and phi
// are bit for bit the full evaluation's; the others' are untouched bit for bit; the per-particle
// limits' minimum is dt_limit exactly. Only the groups holding an active particle are walked.
TEST_CASE("tree gravity: individual time steps: active particles get the full evaluation's a and phi, bit for bit",
          "[gravity_tree]") {
  for (const long long group : {64LL, 8LL}) {
    INFO("group_size " << group);
    TreeGravity g = make_tree({{"group_size", group}});
    CHECK(g.supports_individual_steps());
    const testing::ActiveGravityReport r = testing::check_active_gravity(g, 4000, 23);
    CHECK(r.problems() == "");
    CHECK(g.solver().stats().field_points == r.active);
    CHECK(g.solver().stats().groups_walked <= g.solver().stats().groups);
  }
}

// Individual time steps with only the sinks active, in both softening modes.
TEST_CASE("tree gravity: individual time steps with only the sinks active", "[gravity_tree]") {
  for (const ParamValue& soft : {ParamValue(0.01), ParamValue(std::string("adaptive"))}) {
    State s;
    testing::gas_with_sinks(s.particles, 3000, 31);
    Particles& p = s.particles;
    p.rho.assign(p.size(), 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) p.rho[i] = p.m[i] * std::pow(1.2 / p.h[i], 3);
    TreeGravity g = make_tree({{"softening", soft}});
    g.setup(s);
    CHECK(testing::sinks_only_active_mismatches(g, s) == 0);
  }
}
