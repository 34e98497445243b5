// The cubic-spline (M4) softened point-mass potential and force (Price & Monaghan 2007, hereafter PM07,
// their eqs. A1-A2; docs/physics/gravity.md §2), for a softening length ε with support 2ε (the SPH kernel of
// docs/physics/sph.md §1 with h = ε). Shared by the gravity plugins that sum softened pairs (`direct`,
// `tree`), so that their results can be compared pair for pair.
//
// With q = r/ε, the potential of a unit mass is φ(r) = ψ(q)/ε and the acceleration it causes at separation
// vector d (pointing from the field point to the mass) is +F(r) d, with F(r) = f(q)/(q ε³) = -φ'(r)/r:
//
//   0 <= q < 1:  ψ = (2/3)q² − (3/10)q⁴ + (1/10)q⁵ − 7/5
//                f = (4/3)q − (6/5)q³ + (1/2)q⁴
//   1 <= q < 2:  ψ = (4/3)q² − q³ + (3/10)q⁴ − (1/30)q⁵ − 8/5 + 1/(15q)
//                f = (8/3)q − 3q² + (6/5)q³ − (1/6)q⁴ − 1/(15q²)
//   q >= 2:      ψ = −1/q,  f = 1/q²        (exactly Newtonian: F = 1/r³, φ = −1/r)
//
// f(q) = dψ/dq is the fraction of the kernel's mass inside q; both are continuous at q = 1 and q = 2.
// The functions are written branch-free (all three pieces evaluated, the right one selected) so that the
// pair loops vectorise; the scalar forms here are also what the tests compare with.
//
// Adaptive softening (ε = h, PM07 §2.3 and §3) also needs the derivatives with respect to the length:
//
//   ∂φ/∂ε = −(ψ(q) + q f(q)) / ε²      (zero for q >= 2: the Newtonian tail does not depend on ε)
//   ∂W/∂ε = −(3 w(q) + q w'(q)) / (π ε⁴),   W = w(q)/(π ε³) the M4 density kernel (docs/physics/sph.md §1)
//
// which enter ζ_i = (∂h_i/∂ρ_i) Σ_j m_j ∂φ_ij(h_i)/∂h_i and Ω_i = 1 − (∂h_i/∂ρ_i) Σ_j m_j ∂W_ij(h_i)/∂h_i of
// the correction term (docs/physics/gravity.md §5).
#pragma once

#include <algorithm>
#include <cmath>

namespace cloudfall::softened_gravity {

// Smallest r² used: keeps 1/r finite for a particle's own (or a coincident) pair, whose force is then
// exactly 0 (d = 0) and whose potential is the finite central value −7/5 m/ε.
inline constexpr double min_r2 = 1e-300;

struct SoftenedPair {
  double force;      // F(r): acceleration = m F d
  double potential;  // φ(r) per unit mass
};

#if defined(__GNUC__)
#define CF_ALWAYS_INLINE __attribute__((always_inline))
#else
#define CF_ALWAYS_INLINE
#endif

// F and φ for r² and the inverses rinv = 1/r, einv = 1/ε (computed by the caller, whose choice of
// arithmetic decides the pairwise symmetry; see plugins/gravity_direct/src/direct_sum.cpp).
CF_ALWAYS_INLINE inline SoftenedPair softened_pair(double r2, double rinv, double einv) {
  const double e3inv = einv * einv * einv;
  const double q = r2 * rinv * einv;
  const double q2 = q * q;
  const double rinv3 = rinv * rinv * rinv;
  // 0 <= q < 1
  const double f_in = e3inv * (4.0 / 3.0 + q2 * (-6.0 / 5.0 + 0.5 * q));
  const double p_in = einv * (-7.0 / 5.0 + q2 * (2.0 / 3.0 + q2 * (-3.0 / 10.0 + 0.1 * q)));
  // 1 <= q < 2
  const double f_mid = e3inv * (8.0 / 3.0 + q * (-3.0 + q * (6.0 / 5.0 - q * (1.0 / 6.0)))) -
                       (1.0 / 15.0) * rinv3;
  const double p_mid = einv * (-8.0 / 5.0 + q2 * (4.0 / 3.0 + q * (-1.0 + q * (3.0 / 10.0 - q * (1.0 / 30.0))))) +
                       (1.0 / 15.0) * rinv;
  // q >= 2
  const double f_out = rinv3;
  const double p_out = -rinv;
  const double f = q < 1.0 ? f_in : (q < 2.0 ? f_mid : f_out);
  const double p = q < 1.0 ? p_in : (q < 2.0 ? p_mid : p_out);
  return {f, p};
}

// 1/r and 1/ε for a pair of different softening lengths, symmetrised as ε_ij = ½(ε_i + ε_j) (the rule of
// `direct`, and of `tree` with fixed lengths), with one division: t = 1/(ε r), 1/r = ε t, 1/ε = r t. The
// result is bit-identical for (ε_i, ε_j) and (ε_j, ε_i) (the sum commutes), so a pair evaluated in both of
// its rows gets the same force factor F, and equal and opposite forces.
struct PairInverses {
  double rinv, einv;
};

CF_ALWAYS_INLINE inline PairInverses mean_softening_inverses(double r2, double ei, double ej) {
  const double e = 0.5 * (ei + ej);
  const double r = std::sqrt(r2);
  const double t = 1.0 / (e * r);
  return {e * t, r * t};
}

// Convenience scalar form for a separation r and softening ε (tests, diagnostics).
inline SoftenedPair softened_pair_at(double r, double eps) {
  const double r2 = std::max(r * r, min_r2);
  return softened_pair(r2, 1.0 / std::sqrt(r2), 1.0 / eps);
}

// ∂φ/∂ε per unit mass at q = r/ε (einv = 1/ε): −(ψ + q f)/ε². Branch-free; 0 for q >= 2.
//   0 <= q < 1:  ψ + q f = 2q² − (3/2)q⁴ + (3/5)q⁵ − 7/5
//   1 <= q < 2:  ψ + q f = 4q² − 4q³ + (3/2)q⁴ − (1/5)q⁵ − 8/5
CF_ALWAYS_INLINE inline double softened_dphi_deps(double q, double einv) {
  const double q2 = q * q;
  const double s_in = -7.0 / 5.0 + q2 * (2.0 + q2 * (-3.0 / 2.0 + (3.0 / 5.0) * q));
  const double s_mid = -8.0 / 5.0 + q2 * (4.0 + q * (-4.0 + q * (3.0 / 2.0 - (1.0 / 5.0) * q)));
  const double s = q < 1.0 ? s_in : (q < 2.0 ? s_mid : 0.0);
  return -s * einv * einv;
}

// The M4 kernel W(r, ε) = w(q)/(π ε³), its radial derivative divided by r, (∂W/∂r)/r, and ∂W/∂ε,
// at q = r/ε (einv = 1/ε). Branch-free; all 0 for q >= 2.
//   w = 1 − (3/2)q² + (3/4)q³ (q < 1),  (1/4)(2 − q)³ (1 <= q < 2)
struct KernelTerms {
  double w;          // W
  double dw_dr_r;    // (∂W/∂r) / r  (finite at r = 0: −3/(π ε⁵))
  double dw_deps;    // ∂W/∂ε = −(3w + q w')/(π ε⁴)
};

CF_ALWAYS_INLINE inline KernelTerms m4_kernel_terms(double q, double einv) {
  constexpr double inv_pi = 0.31830988618379067154;
  const double e2 = einv * einv;
  const double norm = inv_pi * e2 * einv;  // 1/(π ε³)
  const double t = 2.0 - q;
  const double w_in = 1.0 + q * q * (-1.5 + 0.75 * q);
  const double w_out = 0.25 * t * t * t;
  const double wq_in = -3.0 + 2.25 * q;       // w'(q)/q
  const double wq_out = -0.75 * t * t / std::max(q, 1.0);  // w'(q)/q (q >= 1 here)
  const bool in = q < 1.0, mid = q < 2.0;
  const double w = in ? w_in : (mid ? w_out : 0.0);
  const double wq = in ? wq_in : (mid ? wq_out : 0.0);
  return {norm * w, norm * e2 * wq, -norm * einv * (3.0 * w + q * q * wq)};
}

}  // namespace cloudfall::softened_gravity
