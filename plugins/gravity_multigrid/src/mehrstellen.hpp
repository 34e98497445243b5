// The compact fourth-order 19-point "Mehrstellen" discretisation of Poisson's equation (Collatz 1960),
// docs/physics/multigrid.md §4:
//
//   L_H φ ≡ (1/6H²) [ 2 Σ_faces φ + Σ_edges φ − 24 φ₀ ]  =  4πG [ ½ ρ₀ + (1/12) Σ_faces ρ ]      (M1)
//
// The left side is ∇²φ + (H²/12)(∇⁴φ + 2 Σ_{a<b} ∂²_a ∂²_b φ...) whose H² error is exactly (H²/12) ∇²(∇²φ)
// = (H²/12) ∇²(4πGρ); the right side is 4πG (ρ + (H²/12)∇²ρ) + O(H⁴), so the two H² errors cancel and the
// scheme is fourth order while coupling only face and edge neighbours (no corners, no second ring).
//
// All functions work on the interior vertices (1 .. n-2 on each axis); boundary vertices hold Dirichlet data.
// Every loop is OpenMP-parallel over k-planes and its result does not depend on the thread count.
#pragma once

#include "grid3d.hpp"

namespace cloudfall::mg {

// rhs = four_pi_G (½ρ₀ + Σ_faces ρ / 12) on the interior, 0 on the boundary (M1 right side).
void mehrstellen_rhs(const Grid3D& rho, double four_pi_G, Grid3D& rhs);

// r = f − L_H u on the interior, 0 on the boundary.
void mehrstellen_residual(const Grid3D& u, const Grid3D& f, Grid3D& r);

// One Gauss–Seidel (SOR with omega ≠ 1) sweep of M1 in four colours,
//   colour(i,j,k) = ((i+k) mod 2) + 2 ((j+k) mod 2),
// a colouring in which no two vertices coupled by the 19-point stencil (face offsets (1,0,0), edge offsets
// (1,1,0) and their permutations and signs) share a colour: the map (i,j,k) -> (i+k, j+k) mod 2 has kernel
// {0, (1,1,1)} and (1,1,1) (a corner) is not in the stencil. Plain red–black fails because edge neighbours
// have equal parity of i+j+k. Each colour's updates are independent, so the sweep is deterministic.
// Returns max |Δu| over the sweep.
double mehrstellen_smooth(Grid3D& u, const Grid3D& f, double omega = 1.0);

// max |L_H u − f| over the interior.
double mehrstellen_max_residual(const Grid3D& u, const Grid3D& f);

// Deconvolution of the cubic-B-spline assignment/interpolation kernel B (mass_assignment.hpp, A1).
// Per axis B has cumulants κ₂ = H²/3, κ₄ = −H⁴/30: it smooths a field by exp(−κ₂k²/2 + κ₄k⁴/24 …), an O(H²)
// error, and, around a compact mass, adds an anisotropic l = 4 near field ∝ κ₄ (a tensor-product kernel's
// fourth-moment tensor is isotropic only when κ₄ = 0). The separable filter S applied with B (to ρ before the
// solve and to φ before the interpolation) gives the kernel S∘B, whose cumulants are the sums of S's and B's:
//   order 1 — three points (−1/6, 4/3, −1/6):       κ₂(S) = −H²/3           → S∘B: κ₂ = 0, κ₄ = −0.70 H⁴
//   order 2 — five points (7, −68, 362, −68, 7)/240: κ₂(S) = −H²/3, κ₄(S) = +H⁴/30 → S∘B: κ₂ = κ₄ = 0
// (for the five-point filter 2b + 8c = −1/3 and 2b + 32c − 3(1/3)² = 1/30 with taps (c, b, 1−2b−2c, b, c)),
// so order 2 leaves an O(H⁶) smoothing error and no l = 4 near-field anisotropy. Each axis's factor acts
// wherever its stencil fits (vertices nearer the ends of a line are copied). tmp is scratch space.
void b_spline_sharpen(Grid3D& g, Grid3D& tmp, int order = 2);

}  // namespace cloudfall::mg
