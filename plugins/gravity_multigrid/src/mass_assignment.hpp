// Particle ↔ grid transfer with the tensor-product cubic B-spline (the M4 kernel with h = H along each axis,
// docs/physics/multigrid.md §2; the "PCS" scheme of Hockney & Eastwood). For s = (x − x0)/H, f = floor(s), t = s − f, the
// four vertices f−1 .. f+2 get
//
//   w₀ = (1−t)³/6,  w₁ = (3t³ − 6t² + 4)/6,  w₂ = (−3t³ + 3t² + 3t + 1)/6,  w₃ = t³/6     (A1)
//
// (Σ w = 1, so mass is conserved exactly: ρ_v = Σ_p m_p w_x w_y w_z / H³). Forces and potentials are
// interpolated back with the same weights, F_p = Σ_v w_x w_y w_z g_v, which makes the particle–grid–particle
// operator symmetric, so the self-force vanishes and pair forces are antisymmetric up to the boundary's
// influence (momentum conservation at the paper's level).
//
// Determinism: particles are counting-sorted (stably) by the first vertex f−1 along the longest grid axis;
// buckets b ≡ c (mod 4) touch disjoint sets of four planes, so the four colour phases run their buckets in
// parallel with no atomics and the sums are formed in the same order whatever the thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "grid3d.hpp"

namespace cloudfall::mg {

// (A1): first vertex index and the four weights along one axis.
inline int bspline_weights(double s, double w[4]) {
  const double fl = static_cast<double>(static_cast<long long>(s >= 0 ? s : s - 1.0));  // floor for s ≥ −1
  const double t = s - fl;
  const double t2 = t * t, t3 = t2 * t, u = 1.0 - t;
  w[0] = u * u * u / 6.0;
  w[1] = (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0;
  w[2] = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0;
  w[3] = t3 / 6.0;
  return static_cast<int>(fl) - 1;
}

class MassAssigner {
 public:
  // rho = Σ m w / H³ of particles idx[0..n) (all if idx is null). Every particle's 4×4×4 support must lie
  // inside the grid (throws std::logic_error otherwise).
  void assign(Grid3D& rho, std::size_t n, const std::uint32_t* idx, const double* x, const double* y,
              const double* z, const double* m);
  // The order of the last assign() call (positions in idx, or particle indices if idx was null), sorted by
  // grid plane: interpolating in this order keeps the grid planes in use in cache.
  const std::vector<std::uint32_t>& order() const { return order_; }

 private:
  std::vector<std::uint32_t> key_, order_;
  std::vector<std::size_t> start_;
};

// Interpolate a 4-component field (gx, gy, gz, φ interleaved per vertex, grid geometry from geom) to the
// particles with the weights (A1). Writes (or adds, if accumulate) the accelerations; writes phi.
// order (optional, n entries): visit positions q = order[o] in that order (MassAssigner::order()).
// active (optional, indexed like x): only the particles with active[p] != 0 (individual time steps).
void interpolate_field4(const Grid3D& geom, const std::vector<double>& field4, std::size_t n, const std::uint32_t* idx,
                        const double* x, const double* y, const double* z, double* ax, double* ay, double* az,
                        double* phi, bool accumulate, const std::uint32_t* order = nullptr,
                        const std::uint8_t* active = nullptr);

}  // namespace cloudfall::mg
