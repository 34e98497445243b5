// Equal-mass particle sets: centre of mass to the origin, and solid-body rotation about z (physics.md §5).
#pragma once

#include <cloudfall/params.hpp>

#include <vector>

namespace cloudfall::ic {

// Shift equal-mass points so that their centre of mass is the origin.
inline void shift_to_centre_of_mass(std::vector<Vec3>& points) {
  if (points.empty()) return;
  Vec3 sum = Vec3::Zero();
  for (const Vec3& p : points) sum += p;
  const Vec3 com = sum / static_cast<double>(points.size());
  for (Vec3& p : points) p -= com;
}

// v = Ω ẑ × r.
inline Vec3 solid_body_velocity(const Vec3& r, double omega) { return Vec3(-omega * r.y(), omega * r.x(), 0.0); }

}  // namespace cloudfall::ic
