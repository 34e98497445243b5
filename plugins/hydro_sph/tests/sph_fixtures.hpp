// Particle set-ups shared by the sph tests: lattices and random clouds in a State.
#pragma once

#include <cloudfall/state.hpp>
#include <cmath>
#include <random>

#include "settings.hpp"
#include "solver.hpp"

namespace cloudfall::sph::test {

// n^3 (or n^d) particles on a cubic lattice of spacing L/n filling [0, L)^d, total density rho0.
inline void cubic_lattice(State& s, int n, double L, double rho0, bool periodic, int dims = 3,
                          double jitter = 0.0, unsigned seed = 1) {
  Particles& p = s.particles;
  const int nz = dims > 2 ? n : 1, ny = dims > 1 ? n : 1;
  p.resize(static_cast<std::size_t>(n) * ny * nz);
  const double dx = L / n;
  const double mass = rho0 * std::pow(dx, dims);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::size_t k = 0;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < n; ++ix, ++k) {
        p.id[k] = static_cast<std::int64_t>(k);
        p.x[k] = (ix + 0.5) * dx + jitter * dx * U(rng);
        p.y[k] = dims > 1 ? (iy + 0.5) * dx + jitter * dx * U(rng) : 0.0;
        p.z[k] = dims > 2 ? (iz + 0.5) * dx + jitter * dx * U(rng) : 0.0;
        p.m[k] = mass;
      }
  for (int d = 0; d < 3; ++d) {
    p.domain.periodic[d] = periodic && d < dims;
    p.domain.lo[d] = 0;
    p.domain.hi[d] = L;
  }
}

// n particles uniformly at random in a sphere of radius R, random masses and velocities (open box).
inline void random_cloud(State& s, std::size_t n, double R, unsigned seed = 7) {
  Particles& p = s.particles;
  p.resize(n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0), Upos(0.5, 1.5);
  for (std::size_t k = 0; k < n; ++k) {
    double x, y, z;
    do {
      x = U(rng);
      y = U(rng);
      z = U(rng);
    } while (x * x + y * y + z * z > 1.0);
    // Centrally condensed (r -> r^2), so that h varies in the adaptive mode.
    const double r = std::sqrt(x * x + y * y + z * z);
    p.id[k] = static_cast<std::int64_t>(k);
    p.x[k] = R * x * r;
    p.y[k] = R * y * r;
    p.z[k] = R * z * r;
    p.vx[k] = U(rng);
    p.vy[k] = U(rng);
    p.vz[k] = U(rng);
    p.m[k] = Upos(rng) / static_cast<double>(n);
    p.u[k] = Upos(rng);
  }
}

// Ideal-gas pressure and sound speed from rho and u, set directly (no EOS module).
inline void ideal_gas_pressure(State& s, double gamma = 5.0 / 3.0) {
  Particles& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.P[i] = (gamma - 1.0) * p.rho[i] * p.u[i];
    p.cs[i] = std::sqrt(gamma * (gamma - 1.0) * p.u[i]);
  }
}

inline void clear_derivatives(State& s) {
  Particles& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) p.ax[i] = p.ay[i] = p.az[i] = p.dudt[i] = 0;
}

inline Settings make_settings(Smoothing mode, double neighbours = 50, int dims = 3) {
  Settings s;
  s.smoothing = mode;
  s.neighbours = neighbours;
  s.dimensions = dims;
  return s;
}

}  // namespace cloudfall::sph::test
