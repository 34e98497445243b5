// An independent reference for the gravity tests with sinks (plugins/gravity_*/tests): the
// cubic-spline softened kernel of Price & Monaghan (2007, their eqs. A1-A2; docs/physics/gravity.md
// §2) written out piece by piece with branches, in long double, and a brute-force sum over every
// pair of massive particles with the pair softening rule the test names. It shares no code with
// sdk/include/cloudfall/softened_gravity.hpp, which the plugins use.
#pragma once

#include <cloudfall/log.hpp>
#include <cloudfall/particles.hpp>
#include <cloudfall/state.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace cloudfall::testing {

// The acceleration of a unit mass at separation d from a unit source is F d; its potential phi.
struct ReferencePair {
  long double force = 0, potential = 0;
};

inline ReferencePair reference_kernel(long double r, long double eps) {
  const long double q = r / eps, q2 = q * q, q3 = q2 * q;
  const long double e3 = eps * eps * eps;
  if (q >= 2) return {1 / (r * r * r), -1 / r};
  if (q < 1)  // f(q)/q and psi(q) of the inner piece
    return {(4.0L / 3 - 6.0L / 5 * q2 + 0.5L * q3) / e3,
            (2.0L / 3 * q2 - 3.0L / 10 * q2 * q2 + 1.0L / 10 * q3 * q2 - 7.0L / 5) / eps};
  return {(8.0L / 3 - 3 * q + 6.0L / 5 * q2 - 1.0L / 6 * q3 - 1 / (15 * q3)) / e3,
          (4.0L / 3 * q2 - q3 + 3.0L / 10 * q2 * q2 - 1.0L / 30 * q3 * q2 - 8.0L / 5 + 1 / (15 * q)) / eps};
}

struct ReferencePoint {
  long double x, y, z, m, eps;
  ParticleType type;
};

// Every massive particle in MassiveParticles' order (gas, then the other types in type order), with
// its softening length eps_of(type, i).
inline std::vector<ReferencePoint> reference_points(const Particles& p,
                                                    const std::function<double(ParticleType, std::size_t)>& eps_of) {
  std::vector<ReferencePoint> out;
  for (ParticleType t : all_particle_types) {
    const ParticleSet& q = p.of(t);
    for (std::size_t i = 0; i < q.size(); ++i) out.push_back({q.x[i], q.y[i], q.z[i], q.m[i], eps_of(t, i), t});
  }
  return out;
}

// The pair rules of the modules, for a pair of points at distance r.
inline ReferencePair mean_softening(const ReferencePoint& i, const ReferencePoint& j, long double r) {
  return reference_kernel(r, 0.5L * (i.eps + j.eps));
}
inline ReferencePair mean_kernel(const ReferencePoint& i, const ReferencePoint& j, long double r) {
  const ReferencePair a = reference_kernel(r, i.eps), b = reference_kernel(r, j.eps);
  return {0.5L * (a.force + b.force), 0.5L * (a.potential + b.potential)};
}

struct ReferenceField {
  // Per point: a, phi, and the scales of their sums (Σ m_j |F| r and Σ m_j |phi_pair|) against which
  // round-off is measured.
  std::vector<long double> ax, ay, az, phi, a_scale, phi_scale;
};

// a_i = Σ_j m_j F_ij d_ij, phi_i = Σ_j m_j phi_ij over the pairs that `counts` accepts (j ≠ i).
inline ReferenceField reference_sum(
    const std::vector<ReferencePoint>& pts,
    const std::function<ReferencePair(const ReferencePoint&, const ReferencePoint&, long double)>& rule,
    const std::function<bool(const ReferencePoint&, const ReferencePoint&)>& counts = nullptr) {
  const std::size_t n = pts.size();
  ReferenceField f;
  for (auto* v : {&f.ax, &f.ay, &f.az, &f.phi, &f.a_scale, &f.phi_scale}) v->assign(n, 0.0L);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || (counts && !counts(pts[i], pts[j]))) continue;
      const long double dx = pts[j].x - pts[i].x, dy = pts[j].y - pts[i].y, dz = pts[j].z - pts[i].z;
      const long double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const ReferencePair k = rule(pts[i], pts[j], r);
      f.ax[i] += pts[j].m * k.force * dx;
      f.ay[i] += pts[j].m * k.force * dy;
      f.az[i] += pts[j].m * k.force * dz;
      f.phi[i] += pts[j].m * k.potential;
      f.a_scale[i] += pts[j].m * std::abs(k.force) * r;
      f.phi_scale[i] += pts[j].m * std::abs(k.potential);
    }
  return f;
}

// The largest deviation of computed fields (per point, massive order) from the reference, each
// relative to its sum's scale: round-off is a few 1e-16 per term.
struct ReferenceDeviation {
  double force = 0, potential = 0;
};

inline ReferenceDeviation reference_deviation(const ReferenceField& ref, std::size_t k0, const ParticleSet& q,
                                              const std::function<bool(std::size_t)>& which = nullptr) {
  ReferenceDeviation d;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (which && !which(i)) continue;
    const std::size_t k = k0 + i;
    const long double ex = q.ax[i] - ref.ax[k], ey = q.ay[i] - ref.ay[k], ez = q.az[i] - ref.az[k];
    d.force = std::max(d.force, static_cast<double>(std::sqrt(ex * ex + ey * ey + ez * ez) / ref.a_scale[k]));
    d.potential = std::max(d.potential, static_cast<double>(std::abs(q.phi[i] - ref.phi[k]) / ref.phi_scale[k]));
  }
  return d;
}

// Where each type starts in the massive order of a Particles.
inline std::size_t massive_start(const Particles& p, ParticleType type) {
  std::size_t k = 0;
  for (ParticleType t : all_particle_types) {
    if (t == type) return k;
    k += p.of(t).size();
  }
  return k;
}

// The gravity tests' set with sinks: n_gas gas particles of total mass 0.9 uniformly at random in
// the unit sphere (h from 0.02 to 0.06) and three sinks of different softening lengths: a light one
// (m = 0.05, eps = 0.005) and a heavier one (m = 0.03, eps = 0.02) 0.0104 apart inside the gas, so that
// their pair and their nearest gas pairs are softened, and one (m = 0.02, eps = 0.08) further out.
inline void gas_with_sinks(Particles& p, std::size_t n_gas, unsigned seed) {
  std::mt19937_64 g(seed);
  auto u = [&g] { return static_cast<double>(g() >> 11) * 0x1.0p-53; };
  p.resize(n_gas);
  for (std::size_t i = 0; i < n_gas; ++i) {
    double x, y, z;
    do {
      x = 2 * u() - 1, y = 2 * u() - 1, z = 2 * u() - 1;
    } while (x * x + y * y + z * z > 1);
    p.id[i] = static_cast<std::int64_t>(i);
    p.x[i] = x, p.y[i] = y, p.z[i] = z;
    p.vx[i] = p.vy[i] = p.vz[i] = 0;
    p.ax[i] = p.ay[i] = p.az[i] = p.phi[i] = 0;
    p.m[i] = 0.9 / static_cast<double>(n_gas);
    p.h[i] = 0.02 + 0.04 * u();
  }
  ParticleSet& s = p.sinks();
  s.resize(3);
  const double pos[3][3] = {{0.1, 0.0, 0.0}, {0.11, 0.003, 0.0}, {-0.5, 0.3, 0.2}};
  const double mass[3] = {0.05, 0.03, 0.02}, eps[3] = {0.005, 0.02, 0.08};
  for (std::size_t i = 0; i < 3; ++i) {
    s.id[i] = static_cast<std::int64_t>(n_gas + i);
    s.x[i] = pos[i][0], s.y[i] = pos[i][1], s.z[i] = pos[i][2];
    s.vx[i] = s.vy[i] = s.vz[i] = 0;
    s.ax[i] = s.ay[i] = s.az[i] = s.phi[i] = 0;
    s.m[i] = mass[i];
    s.h[i] = eps[i];
  }
}

// A Log that keeps what a module says (the gravity modules warn once about a length they supplied).
struct CapturingLog final : Log {
  std::vector<std::string> lines;
  void info(const std::string& m) override { lines.push_back(m); }
  void warn(const std::string& m) override { lines.push_back(m); }
};

// Sink `sink` of `base` with h = 0 against the same set with h = length, each evaluated (a and phi
// cleared first) by a fresh module from make(): whether every particle's a and phi are the same bits
// (as they are when the module gives the sink that length), and what the h = 0 evaluation logged.
struct DefaultedLength {
  bool same = false;
  std::vector<std::string> log;
};

template <class Make>
DefaultedLength defaulted_length(const State& base, std::size_t sink, double length, Make make) {
  State a = base, b = base;
  a.particles.sinks().h[sink] = 0.0;
  b.particles.sinks().h[sink] = length;
  CapturingLog log;
  a.log = &log;
  b.log = nullptr;
  for (State* t : {&a, &b})
    for (ParticleSet* q : t->particles.massive_sets())
      for (auto* v : {&q->ax, &q->ay, &q->az, &q->phi}) std::fill(v->begin(), v->end(), 0.0);
  auto ga = make();
  auto gb = make();
  ga.setup(a), gb.setup(b);
  ga.accelerations(a), gb.accelerations(b);
  DefaultedLength r;
  r.same = true;
  for (ParticleType t : {ParticleType::Gas, ParticleType::Sink}) {
    const ParticleSet &qa = a.particles.of(t), &qb = b.particles.of(t);
    r.same = r.same && qa.ax == qb.ax && qa.ay == qb.ay && qa.az == qb.az && qa.phi == qb.phi;
  }
  r.log = log.lines;
  return r;
}

// The gravity time step by hand, min_i (2 eta eps_i / |a_i|)^(1/2) over every massive particle, from
// the accelerations as they are (the module's own, when they started at 0): eps_i = gas_eps for the
// gas, a sink's own h.
inline double gravity_time_step_by_hand(const Particles& p, double eta, double gas_eps) {
  double dt = std::numeric_limits<double>::infinity();
  for (const ParticleSet* q : p.massive_sets())
    for (std::size_t i = 0; i < q->size(); ++i) {
      const double a = std::sqrt(q->ax[i] * q->ax[i] + q->ay[i] * q->ay[i] + q->az[i] * q->az[i]);
      dt = std::min(dt, std::sqrt(2 * eta * (q->type() == ParticleType::Gas ? gas_eps : q->h[i]) / a));
    }
  return dt;
}

// Σ m a over every particle of every type, relative to Σ m |a|.
inline double relative_momentum_change(const Particles& p) {
  long double sx = 0, sy = 0, sz = 0, scale = 0;
  for (const ParticleSet* q : p.massive_sets())
    for (std::size_t i = 0; i < q->size(); ++i) {
      sx += q->m[i] * q->ax[i], sy += q->m[i] * q->ay[i], sz += q->m[i] * q->az[i];
      scale += q->m[i] * std::sqrt(q->ax[i] * q->ax[i] + q->ay[i] * q->ay[i] + q->az[i] * q->az[i]);
    }
  return static_cast<double>(std::sqrt(sx * sx + sy * sy + sz * sz) / scale);
}

}  // namespace cloudfall::testing
