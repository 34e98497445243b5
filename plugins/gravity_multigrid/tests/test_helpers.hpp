// Particle sets, reference fields and error statistics for the multigrid gravity tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <random>
#include <vector>

namespace mgtest {

struct Particles {
  std::vector<double> x, y, z, m, h;
  std::size_t size() const { return x.size(); }
  void add(double px, double py, double pz, double pm) {
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
    m.push_back(pm);
  }
  void set_equal_masses(double M) {
    m.assign(x.size(), M / static_cast<double>(x.size()));
  }
};

struct Field {
  std::vector<double> ax, ay, az, phi;
  explicit Field(std::size_t n = 0) : ax(n), ay(n), az(n), phi(n) {}
};

// Body-centred-cubic lattice points within radius R of the origin, about n of them (docs/physics/initial_conditions.md §2).
inline Particles bcc_sphere(std::size_t n, double R, double M) {
  Particles p;
  const double a = R * std::cbrt(8.0 * M_PI / (3.0 * static_cast<double>(n)));  // 2 points per a³
  const int k = static_cast<int>(std::ceil(R / a)) + 1;
  for (int i = -k; i <= k; ++i)
    for (int j = -k; j <= k; ++j)
      for (int l = -k; l <= k; ++l)
        for (int c = 0; c < 2; ++c) {
          const double px = (i + 0.5 * c + 0.25) * a, py = (j + 0.5 * c + 0.25) * a, pz = (l + 0.5 * c + 0.25) * a;
          if (px * px + py * py + pz * pz < R * R) p.add(px, py, pz, 0.0);
        }
  // Rescale so that the lattice's number density times (4π/3)R³ is exactly the count kept: the interior
  // enclosed mass is then M r³/R³ exactly (otherwise the jagged surface biases it by O(a/R)).
  const double s = std::cbrt(4.0 * M_PI / 3.0 * R * R * R * 2.0 / (a * a * a) / static_cast<double>(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] *= s;
    p.y[i] *= s;
    p.z[i] *= s;
  }
  p.set_equal_masses(M);
  return p;
}

// Uniform random sphere, eq. 8.1 of ML91.
inline Particles random_sphere(std::size_t n, double R, double M, unsigned seed) {
  Particles p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = R * std::cbrt(U(rng)), ct = 2.0 * U(rng) - 1.0, ph = 2.0 * M_PI * U(rng);
    const double st = std::sqrt(std::max(0.0, 1.0 - ct * ct));
    p.add(r * st * std::cos(ph), r * st * std::sin(ph), r * ct, 0.0);
  }
  p.set_equal_masses(M);
  return p;
}

// A quiet Plummer sphere (scale a, untruncated mass M) truncated at rt: a bcc unit-sphere lattice stretched
// radially so that the enclosed mass fraction is preserved, r' = a u/√(1−u²), u = r rt/√(rt²+a²).
// Total mass M rt³/(rt²+a²)^{3/2}.
inline Particles quiet_plummer(std::size_t n, double a, double rt, double M) {
  Particles p = bcc_sphere(n, 1.0, 1.0);
  const double ft = rt / std::sqrt(rt * rt + a * a);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
    if (r == 0) continue;
    const double u = std::min(r, 1.0 - 1e-9) * ft, rp = a * u / std::sqrt(1.0 - u * u), s = rp / r;
    p.x[i] *= s;
    p.y[i] *= s;
    p.z[i] *= s;
  }
  p.set_equal_masses(M * ft * ft * ft);
  return p;
}

// Truncated Plummer field at radius r < rt (mass M untruncated): g_r = −G M r/(r²+a²)^{3/2};
// φ = −GM/√(r²+a²) + G M a²/(rt²+a²)^{3/2} (the removed outer shells give a constant inside rt).
inline double plummer_gr(double r, double a, double M, double G) { return -G * M * r / std::pow(r * r + a * a, 1.5); }
inline double plummer_phi(double r, double a, double rt, double M, double G) {
  return -G * M / std::sqrt(r * r + a * a) + G * M * a * a / std::pow(rt * rt + a * a, 1.5);
}

// Maclaurin disk of radius R, mass M in z = 0, sampled quietly: the radial map of eq. 8.2 applied to the
// Vogel (sunflower) sequence r_k = R(1 − (1 − (k+½)/n)^{2/3})^{1/2}, θ_k = k × golden angle.
inline Particles quiet_maclaurin(std::size_t n, double R, double M) {
  Particles p;
  const double ga = M_PI * (3.0 - std::sqrt(5.0));
  for (std::size_t k = 0; k < n; ++k) {
    const double q = (k + 0.5) / static_cast<double>(n);
    const double r = R * std::sqrt(1.0 - std::pow(1.0 - q, 2.0 / 3.0)), t = ga * static_cast<double>(k);
    p.add(r * std::cos(t), r * std::sin(t), 0.0, 0.0);
  }
  p.set_equal_masses(M);
  return p;
}

// Direct summation, Plummer-softened with ε (ε = 0: Newtonian), O(N²), for reference values.
inline Field direct(const Particles& p, double G, double eps) {
  const std::size_t n = p.size();
  Field f(n);
  const double e2 = eps * eps;
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t i = 0; i < n; ++i) {
    double gx = 0, gy = 0, gz = 0, ph = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
      const double r2 = dx * dx + dy * dy + dz * dz + e2;
      const double ir = 1.0 / std::sqrt(r2), ir3 = ir * ir * ir * p.m[j];
      gx += dx * ir3;
      gy += dy * ir3;
      gz += dz * ir3;
      ph -= p.m[j] * ir;
    }
    f.ax[i] = G * gx;
    f.ay[i] = G * gy;
    f.az[i] = G * gz;
    f.phi[i] = G * ph;
  }
  return f;
}

struct ErrStats {
  double median = 0, p99 = 0, max = 0;
  std::size_t n = 0;
};

inline ErrStats stats(std::vector<double> e) {
  ErrStats s;
  s.n = e.size();
  if (e.empty()) return s;
  std::sort(e.begin(), e.end());
  s.median = e[e.size() / 2];
  s.p99 = e[std::min(e.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(e.size())))];
  s.max = e.back();
  return s;
}

inline void report(const char* what, const ErrStats& s) {
  std::printf("  %-58s n=%7zu  median %.3e  p99 %.3e  max %.3e\n", what, s.n, s.median, s.p99, s.max);
}

}  // namespace mgtest
