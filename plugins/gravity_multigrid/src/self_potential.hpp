// The grid's self-potential of a particle: the part of φ at particle p that its own mass produces through
// assignment (A1), the deconvolution filter S, the Mehrstellen solve (M1), S again and interpolation (A1):
//
//   φ_self(p) = −G m_p K(t_p) / H,   K(t) = −Σ_{v,v'} w_v(t) w_{v'}(t) Γ(v − v'),
//
// with t_p the particle's fractional position in its cell (per axis), w the weights (A1) and Γ(d) the grid
// response at offset d (cells) to a unit vertex mass (H = G = 1). K depends only on t and the deconvolution
// order: it is 1.99 at a vertex and 1.64 at a cell centre with the five-point filter. Γ comes from one solve
// on a 49³ box with the exact −1/r on its faces (at 24 cells the discrete and continuum Green's functions
// agree to ~1e-7); K is tabulated on 9 points per axis over t ∈ [0, ½] (K(t) = K(1−t)) and interpolated
// trilinearly (error ~1e-4 of K). Subtracting φ_self leaves the potential of the other particles, so that
// ½ Σ m φ is a pair energy without the H-dependent self-energy Σ m² K/(2H).
#pragma once

#include <array>
#include <vector>

namespace cloudfall::mg {

class SelfPotential {
 public:
  explicit SelfPotential(int deconvolve = 2);
  // K(t) for fractional cell positions t ∈ [0, 1) on each axis.
  double K(double tx, double ty, double tz) const;

 private:
  static constexpr int kN = 9;  // table points per axis over [0, ½]
  std::vector<double> table_;   // kN³, index (i, j, k) with i fastest
};

// The table for a deconvolution order (0, 1, 2), built once on first use (thread-safe).
const SelfPotential& self_potential_table(int deconvolve);

}  // namespace cloudfall::mg
