#include "sink_physics.hpp"

#include <cloudfall/softened_gravity.hpp>

#include <cmath>

namespace cloudfall::sinks {

namespace {

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace

void absorb(Body& a, const Body& b) {
  const double m = a.m + b.m;
  const double fa = a.m / m, fb = b.m / m;
  const double mu = a.m * fb;  // m_a m_b / m
  Vec3 dx, dv;
  for (int c = 0; c < 3; ++c) dx[c] = b.x[c] - a.x[c], dv[c] = b.v[c] - a.v[c];
  const Vec3 orbit = cross(dx, dv);
  for (int c = 0; c < 3; ++c) {
    a.x[c] = fa * a.x[c] + fb * b.x[c];
    a.v[c] = fa * a.v[c] + fb * b.v[c];
    a.a[c] = fa * a.a[c] + fb * b.a[c];
    a.spin[c] += b.spin[c] + mu * orbit[c];
  }
  a.m = m;
}

GroupEnergies group_energies(const Group& g) {
  const std::size_t n = g.size();
  double M = 0;
  Vec3 xc{}, vc{};
  for (std::size_t i = 0; i < n; ++i) {
    M += g.m[i];
    xc[0] += g.m[i] * g.x[i], xc[1] += g.m[i] * g.y[i], xc[2] += g.m[i] * g.z[i];
    vc[0] += g.m[i] * g.vx[i], vc[1] += g.m[i] * g.vy[i], vc[2] += g.m[i] * g.vz[i];
  }
  for (int c = 0; c < 3; ++c) xc[c] /= M, vc[c] /= M;
  GroupEnergies e;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 dx{g.x[i] - xc[0], g.y[i] - xc[1], g.z[i] - xc[2]};
    const Vec3 dv{g.vx[i] - vc[0], g.vy[i] - vc[1], g.vz[i] - vc[2]};
    const double v2 = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2];
    const double r2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
    e.thermal += g.m[i] * g.u[i];
    e.kinetic += 0.5 * g.m[i] * v2;
    if (r2 > 0) {
      const Vec3 l = cross(dx, dv);
      e.rotational += 0.5 * g.m[i] * (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]) / r2;
    }
    for (std::size_t j = i + 1; j < n; ++j) {
      const double rx = g.x[i] - g.x[j], ry = g.y[i] - g.y[j], rz = g.z[i] - g.z[j];
      const double r = std::sqrt(rx * rx + ry * ry + rz * rz);
      const double eps = 0.5 * (g.h[i] + g.h[j]);
      e.gravitational += g.m[i] * g.m[j] * softened_gravity::softened_pair_at(r, eps).potential;
    }
  }
  return e;
}

double convergence(const Group& g, std::size_t c) {
  double s = 0;
  for (std::size_t j = 0; j < g.size(); ++j)
    s += g.m[j] * ((g.vx[j] - g.vx[c]) * (g.x[j] - g.x[c]) + (g.vy[j] - g.vy[c]) * (g.y[j] - g.y[c]) +
                   (g.vz[j] - g.vz[c]) * (g.z[j] - g.z[c]));
  return s;
}

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::Formed: return "formed";
    case Verdict::TooFew: return "too few particles within the accretion radius";
    case Verdict::NotMinimum: return "not at the potential minimum";
    case Verdict::Diverging: return "flow not converging";
    case Verdict::NotJeansUnstable: return "thermal/|gravitational| > 1/2 (not Jeans unstable)";
    case Verdict::Rotating: return "(thermal + rotational)/|gravitational| > 1";
    case Verdict::Unbound: return "not bound";
  }
  return "?";
}

Verdict creation_verdict(const Group& g, std::size_t c, std::size_t min_members, GroupEnergies* out) {
  if (g.size() < min_members) return Verdict::TooFew;
  for (std::size_t j = 0; j < g.size(); ++j)
    if (g.phi[j] < g.phi[c]) return Verdict::NotMinimum;
  if (!(convergence(g, c) < 0)) return Verdict::Diverging;
  const GroupEnergies e = group_energies(g);
  if (out) *out = e;
  if (!(e.gravitational < 0) || e.alpha() > 0.5) return Verdict::NotJeansUnstable;
  if (e.alpha() + e.beta() > 1.0) return Verdict::Rotating;
  if (!(e.total() < 0)) return Verdict::Unbound;
  return Verdict::Formed;
}

Body merge_group(const Group& g) {
  Body sink;
  for (std::size_t i = 0; i < g.size(); ++i) {
    Body b;
    b.m = g.m[i];
    b.x = {g.x[i], g.y[i], g.z[i]};
    b.v = {g.vx[i], g.vy[i], g.vz[i]};
    b.a = {g.ax[i], g.ay[i], g.az[i]};
    if (i == 0)
      sink = b;
    else
      absorb(sink, b);
  }
  return sink;
}

BoundTest accretion_test(const Vec3& dx, const Vec3& dv, double sink_mass, double gas_mass, double r_acc) {
  const double r = std::sqrt(dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]);
  const double gm = sink_mass + gas_mass;
  BoundTest t;
  t.energy = 0.5 * (dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]) - gm / std::max(r, 1e-300);
  const Vec3 l = cross(dx, dv);
  const double j2 = l[0] * l[0] + l[1] * l[1] + l[2] * l[2];
  t.accrete = t.energy < 0 && j2 < gm * r_acc;
  return t;
}

}  // namespace cloudfall::sinks
