// The body-centred-cubic lattice (cube corners plus cube centres) cut to a ball (ML91 §8; docs/physics/initial_conditions.md §2).
#pragma once

#include <cloudfall/params.hpp>

#include <cstddef>
#include <vector>

namespace cloudfall::sphere_ic {

struct BccBall {
  std::vector<Vec3> points;  // code units, before any centre-of-mass shift
  double spacing = 0;        // cube edge a
};

// The lattice is {(i, j, k) + s (½, ½, ½) + offset : s = 0, 1} × a, offset in units of a.
//
// Given a target count: the lattice points sorted by distance from the origin form shells (points at the
// same distance, e.g. the 8 body centres at √3/2 a); a cut can only fall between shells, so the attainable
// counts are the shell boundaries. The count chosen is the attainable one nearest `target`, and the spacing
// puts the ball's surface halfway (in radius) between the last shell kept and the first one left out, so
// that rounding cannot move a point across it.
BccBall bcc_ball_with_count(std::size_t target, double radius, const Vec3& offset);

// Given the spacing: every lattice point within `radius` (a shell within 1e-12 of the surface is kept).
BccBall bcc_ball_with_spacing(double spacing, double radius, const Vec3& offset);

// The low-density background around the cloud: the points of a bcc lattice of the given spacing
// with a lattice point at the origin (offset 0, so the shell is centrosymmetric and its centre of
// mass is the origin) at r_in < r <= r_out.
BccBall bcc_shell(double spacing, double r_in, double r_out);

// Stretch a uniform ball of radius R radially about the origin to rho ~ 1/r: a point at r_u goes to
// r = R (r_u/R)^(3/2). The map is monotone in radius, so the mass inside r is the uniform ball's mass inside
// r_u = R (r/R)^(2/3), M (r_u/R)^3 = M (r/R)^2: the profile of rho = M/(2 pi R^2 r). The directions, hence the
// lattice's angular order, are kept.
void stretch_to_inverse_r(std::vector<Vec3>& points, double radius);

// The azimuthal m = 2 perturbation of the Boss-Bodenheimer test (issue 13 item 4):
// rho = rho0 [1 + A cos 2 phi], made by moving each point in azimuth about the z axis from phi to
// phi', with phi' + (A/2) sin 2 phi' = phi (the cumulative mass in azimuth of the perturbed
// density), keeping its cylindrical radius and z. 0 <= A < 1.
void perturb_m2(std::vector<Vec3>& points, double amplitude);

}  // namespace cloudfall::sphere_ic
