// Exterior multipole expansion of a set of point masses about a centre c (ML91 §6: "the surface potential
// calculated by multipole moments"). With the regular solid harmonics (Condon–Shortley phase)
//
//   S_l^m(r) = r^l P_l^m(cos θ) e^{imφ},   m ≥ 0,
//
// computed by the recursion S_m^m = (−1)^m (2m−1)!! (x + iy)^m, S_{m+1}^m = (2m+1) z S_m^m,
// (l−m) S_l^m = (2l−1) z S_{l−1}^m − (l+m−1) r² S_{l−2}^m, the addition theorem gives
//
//   φ(r) = −G Σ_{l=0}^{L} [ M_l^0 S_l^0(r) + 2 Σ_{m=1}^{l} (l−m)!/(l+m)! Re(M_l^m S_l^m(r)) ] / r^{2l+1},   (MP1)
//   M_l^m = Σ_p m_p conj(S_l^m(r_p − c)),
//
// valid for |r − c| > max_p |r_p − c|. The moments are summed over fixed blocks of particles and the block
// sums added in order, so the result does not depend on the thread count.
#pragma once

#include <complex>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "grid3d.hpp"

namespace cloudfall::mg {

class Multipole {
 public:
  // Moments of particles idx[0..n) (or 0..n if idx is null) about (cx, cy, cz), up to order lmax ≥ 0.
  void compute(std::size_t n, const std::uint32_t* idx, const double* x, const double* y, const double* z,
               const double* m, double cx, double cy, double cz, int lmax);
  // Moments of the vertex masses ρ_v H³ of a grid (vertices with ρ_v = 0 skipped), summed per k-plane and
  // the planes added in order (deterministic). Cheaper than the particles when N is large, and it is the
  // mass distribution that the grid actually solves for.
  void compute_from_grid(const Grid3D& rho, double cx, double cy, double cz, int lmax);
  // The sum in (MP1), so that φ = −G × value.
  double potential_over_minus_G(double x, double y, double z) const;
  int order() const { return lmax_; }
  double mass() const { return lmax_ >= 0 ? moments_[0].real() : 0.0; }

 private:
  void set_order(int lmax, double cx, double cy, double cz);
  int lmax_ = -1;
  double cx_ = 0, cy_ = 0, cz_ = 0;
  std::vector<std::complex<double>> moments_;  // (l, m), m ≤ l, packed l(l+1)/2 + m
  std::vector<double> ratio_;                  // 2 (l−m)!/(l+m)! (1 for m = 0)
  std::vector<double> ca_, cb_;                // the recursion's (2l−1)/(l−m) and (l+m−1)/(l−m), packed
};

}  // namespace cloudfall::mg
