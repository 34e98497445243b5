// Direct-sum softened gravity: for every i, a_i = G Σ_j m_j F(r_ij, ε_ij) (r_j − r_i) and
// φ_i = G Σ_{j≠i} m_j φ(r_ij, ε_ij) (docs/physics/gravity.md §2; sdk/include/cloudfall/softened_gravity.hpp).
//
// Pairwise symmetry. The pair (i, j) is evaluated twice, once in row i and once in row j. Every quantity
// the pair term depends on is computed by an expression symmetric in i and j, with the same operation
// order: d = r_j − r_i changes sign exactly, r² = dx² + dy² + dz² is bit-identical, ε_ij = ½(ε_i + ε_j)
// is commutative, and 1/r, 1/ε come from r² and ε_ij only. So F_ij = F_ji bit for bit and the pair force
// is antisymmetric up to the final products m_j F d (one rounding each); Σ m a is then zero to the
// rounding of the row sums (tests/test_direct_gravity.cpp measures it).
//
// Speed. The inner j loop has no branch: all three pieces of the kernel are evaluated and selected, the
// particle's own pair is harmless (r² clamped to min_r2, d = 0), so the loop vectorises. The row function
// is compiled for AVX-512, AVX2+FMA and baseline x86-64 and picked at load time (GCC target_clones).
#include "direct_sum.hpp"

#include <algorithm>
#include <cmath>

#include "softened_kernel.hpp"

namespace cloudfall::direct_gravity {
namespace {

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(CF_DIRECT_NO_CLONES)
#define CF_DIRECT_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define CF_DIRECT_CLONES
#endif

// Rows [r0, r1) of the field points (row r is particle rows[r], or r without a row list) in Fixed mode.
CF_DIRECT_CLONES
void rows_fixed(const DirectSumInput& in, std::size_t r0, std::size_t r1, double* gx, double* gy, double* gz,
                double* phi) {
  const double* __restrict x = in.x;
  const double* __restrict y = in.y;
  const double* __restrict z = in.z;
  const double* __restrict m = in.m;
  const std::size_t n = in.n;
  const double einv = 1.0 / in.eps_fixed;
  for (std::size_t r = r0; r < r1; ++r) {
    const std::size_t i = in.rows ? in.rows[r] : r;
    const double xi = x[i], yi = y[i], zi = z[i];
    double sx = 0, sy = 0, sz = 0, sp = 0;
#pragma omp simd reduction(+ : sx, sy, sz, sp)
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = x[j] - xi, dy = y[j] - yi, dz = z[j] - zi;
      const double r2 = std::max(dx * dx + dy * dy + dz * dz, min_r2);
      const double rinv = 1.0 / std::sqrt(r2);
      const SoftenedPair k = softened_pair(r2, rinv, einv);
      const double mf = m[j] * k.force;
      sx += mf * dx;
      sy += mf * dy;
      sz += mf * dz;
      sp += m[j] * k.potential;
    }
    const double self = softened_pair(min_r2, 1.0 / std::sqrt(min_r2), einv).potential;
    gx[i] = in.G * sx;
    gy[i] = in.G * sy;
    gz[i] = in.G * sz;
    phi[i] = in.G * (sp - m[i] * self);
  }
}

// The same in SmoothingLength mode.
CF_DIRECT_CLONES
void rows_symmetric(const DirectSumInput& in, std::size_t r0, std::size_t r1, double* gx, double* gy,
                    double* gz, double* phi) {
  const double* __restrict x = in.x;
  const double* __restrict y = in.y;
  const double* __restrict z = in.z;
  const double* __restrict m = in.m;
  const double* __restrict eps = in.eps;
  const std::size_t n = in.n;
  for (std::size_t r = r0; r < r1; ++r) {
    const std::size_t i = in.rows ? in.rows[r] : r;
    const double xi = x[i], yi = y[i], zi = z[i], ei = eps[i];
    double sx = 0, sy = 0, sz = 0, sp = 0;
#pragma omp simd reduction(+ : sx, sy, sz, sp)
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = x[j] - xi, dy = y[j] - yi, dz = z[j] - zi;
      const double r2 = std::max(dx * dx + dy * dy + dz * dz, min_r2);
      const PairInverses inv = mean_softening_inverses(r2, ei, eps[j]);
      const SoftenedPair k = softened_pair(r2, inv.rinv, inv.einv);
      const double mf = m[j] * k.force;
      sx += mf * dx;
      sy += mf * dy;
      sz += mf * dz;
      sp += m[j] * k.potential;
    }
    const PairInverses self_inv = mean_softening_inverses(min_r2, ei, ei);
    const double self = softened_pair(min_r2, self_inv.rinv, self_inv.einv).potential;
    gx[i] = in.G * sx;
    gy[i] = in.G * sy;
    gz[i] = in.G * sz;
    phi[i] = in.G * (sp - m[i] * self);
  }
}

}  // namespace

void direct_sum(const DirectSumInput& in, double* gx, double* gy, double* gz, double* phi) {
  constexpr std::size_t block = 16;  // rows per scheduling unit
  const std::size_t n_rows = in.rows ? in.n_rows : in.n;
  const long long nblocks = static_cast<long long>((n_rows + block - 1) / block);
  const bool fixed = in.mode == SofteningMode::Fixed;
#pragma omp parallel for schedule(dynamic, 4)
  for (long long b = 0; b < nblocks; ++b) {
    const std::size_t i0 = static_cast<std::size_t>(b) * block;
    const std::size_t i1 = std::min(n_rows, i0 + block);
    if (fixed)
      rows_fixed(in, i0, i1, gx, gy, gz, phi);
    else
      rows_symmetric(in, i0, i1, gx, gy, gz, phi);
  }
}

}  // namespace cloudfall::direct_gravity
