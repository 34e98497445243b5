#include "sink_coupling.hpp"

#include <cloudfall/softened_gravity.hpp>

#include <algorithm>
#include <cmath>

namespace cloudfall::mg {

namespace sg = cloudfall::softened_gravity;

namespace {

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define CF_SINK_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define CF_SINK_CLONES
#endif

// The pairs of grid particles [i0, i1) with sink (xs, ys, zs), G m_s = ms, 1/ε_s = einv: adds to the
// particles' g and phi, returns the block's g and phi on the sink (G m_i F (−d), G m_i phi).
CF_SINK_CLONES
void block_pairs(const double* __restrict x, const double* __restrict y, const double* __restrict z,
                 const double* __restrict m, std::size_t i0, std::size_t i1, double xs, double ys, double zs, double ms,
                 double einv, double G, double* __restrict gx, double* __restrict gy, double* __restrict gz,
                 double* __restrict phi, double* out) {
  double sx = 0, sy = 0, sz = 0, sp = 0;
#pragma omp simd reduction(+ : sx, sy, sz, sp)
  for (std::size_t i = i0; i < i1; ++i) {
    const double dx = xs - x[i], dy = ys - y[i], dz = zs - z[i];  // from the particle to the sink
    const double r2 = std::max(dx * dx + dy * dy + dz * dz, sg::min_r2);
    const sg::SoftenedPair k = sg::softened_pair(r2, 1.0 / std::sqrt(r2), einv);
    const double fx = k.force * dx, fy = k.force * dy, fz = k.force * dz;
    gx[i] += ms * fx;
    gy[i] += ms * fy;
    gz[i] += ms * fz;
    phi[i] += ms * k.potential;
    const double mi = G * m[i];
    sx -= mi * fx;
    sy -= mi * fy;
    sz -= mi * fz;
    sp += mi * k.potential;
  }
  out[0] = sx, out[1] = sy, out[2] = sz, out[3] = sp;
}

}  // namespace

void SinkCoupling::compute(const PointMasses& grid, const PointMasses& sinks, const double* eps, double G,
                           double* gx, double* gy, double* gz, double* phi, double* sgx, double* sgy, double* sgz,
                           double* sphi) {
  constexpr std::size_t block = 4096;  // grid particles per block (fixed: the sums do not depend on threads)
  const std::size_t ns = sinks.n, ng = grid.n;
  const std::size_t nb = (ng + block - 1) / block;
  partial_.assign(nb * ns * 4, 0.0);
  const std::ptrdiff_t snb = static_cast<std::ptrdiff_t>(nb);
  // Sink–particle pairs: each once, ε = ε_s.
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t b = 0; b < snb; ++b) {
    const std::size_t i0 = static_cast<std::size_t>(b) * block, i1 = std::min(ng, i0 + block);
    for (std::size_t s = 0; s < ns; ++s)
      block_pairs(grid.x, grid.y, grid.z, grid.m, i0, i1, sinks.x[s], sinks.y[s], sinks.z[s], G * sinks.m[s],
                  1.0 / eps[s], G, gx, gy, gz, phi, partial_.data() + 4 * (static_cast<std::size_t>(b) * ns + s));
  }
  for (std::size_t s = 0; s < ns; ++s) {
    double a[4] = {0, 0, 0, 0};
    for (std::size_t b = 0; b < nb; ++b)
      for (int c = 0; c < 4; ++c) a[c] += partial_[4 * (b * ns + s) + static_cast<std::size_t>(c)];
    // Sink–sink pairs: ε = ½(ε_s + ε_t), the factors symmetric in the pair.
    for (std::size_t t = 0; t < ns; ++t) {
      if (t == s) continue;
      const double dx = sinks.x[t] - sinks.x[s], dy = sinks.y[t] - sinks.y[s], dz = sinks.z[t] - sinks.z[s];
      const double r2 = std::max(dx * dx + dy * dy + dz * dz, sg::min_r2);
      const sg::PairInverses inv = sg::mean_softening_inverses(r2, eps[s], eps[t]);
      const sg::SoftenedPair k = sg::softened_pair(r2, inv.rinv, inv.einv);
      const double mt = G * sinks.m[t];
      a[0] += mt * k.force * dx;
      a[1] += mt * k.force * dy;
      a[2] += mt * k.force * dz;
      a[3] += mt * k.potential;
    }
    sgx[s] = a[0], sgy[s] = a[1], sgz[s] = a[2], sphi[s] = a[3];
  }
}

}  // namespace cloudfall::mg
