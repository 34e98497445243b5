// Transfers between vertex-centred grids whose cell widths differ by a factor of two (ML91 §6: "each of
// which uses a cell width twice that of the next finest").
//
//   restriction   : full weighting, the tensor product of (¼, ½, ¼)            (second order, 27 points)
//   prolongation  : trilinear, for multigrid corrections                         (second order)
//   interpolation : tricubic Lagrange, for full-multigrid starts and for the coarse cubical box →
//                   snug fine box transfer (fourth order: ¼-points use (−1, 9, 9, −1)/16, next to an end
//                   the one-sided (5, 15, −5, 1)/16)
//
// Full weighting + linear interpolation satisfy the usual order rule m_R + m_P = 4 > 2 (the order of the
// PDE) for the correction scheme; the tricubic interpolation preserves the fourth-order accuracy of the
// solution where a whole solution (not a correction) is transferred.
#pragma once

#include "grid3d.hpp"

namespace cloudfall::mg {

// coarse interior = FW(fine); coarse boundary = 0. coarse must already have the shape ((n-1)/2 + 1).
void restrict_full_weighting(const Grid3D& fine, Grid3D& coarse);

// fine interior += trilinear(coarse); fine boundary untouched.
void prolong_linear_add(const Grid3D& coarse, Grid3D& fine);

// Copy the boundary values of fine onto the (coincident) boundary vertices of coarse.
void inject_boundary(const Grid3D& fine, Grid3D& coarse);

// Tricubic interpolation of coarse onto fine, where fine's cell is half of coarse's and fine vertex (0,0,0)
// coincides with coarse vertex (ox, oy, oz). Fine must lie inside coarse. If interior_only, the boundary
// vertices of fine are left unchanged. tmp1, tmp2 are scratch.
void interpolate_cubic(const Grid3D& coarse, int ox, int oy, int oz, Grid3D& fine, bool interior_only, Grid3D& tmp1,
                       Grid3D& tmp2);

// Tricubic (four-point Lagrange) interpolation of src onto every vertex of dst, two axis-aligned
// lattices of any origins and cell widths; src is taken as 0 outside its vertices. tmp1, tmp2 scratch.
void interpolate_cubic_onto(const Grid3D& src, Grid3D& dst, Grid3D& tmp1, Grid3D& tmp2);

}  // namespace cloudfall::mg
