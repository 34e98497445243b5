// Helpers shared by initial-condition plugins: portable random deviates, centring, solid-body rotation.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "cloudfall/params.hpp"

namespace cloudfall::ic {

// A uniform deviate in the open interval (0, 1) from std::mt19937_64, bit-identical on every platform
// (std::uniform_real_distribution's algorithm is implementation-defined): the top 53 bits of one draw,
// centred in their interval, (k + 1/2) 2^-53, so never exactly 0 or 1 (ML91 sec. 8 takes 0 < q < 1).
inline double uniform_open01(std::mt19937_64& rng) {
  return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
}

// Shift equal-mass points so that their centre of mass is the origin.
inline void shift_to_centre_of_mass(std::vector<Vec3>& points) {
  if (points.empty()) return;
  Vec3 sum = Vec3::Zero();
  for (const Vec3& p : points) sum += p;
  const Vec3 com = sum / static_cast<double>(points.size());
  for (Vec3& p : points) p -= com;
}

// v = Omega z x r (docs/physics/initial_conditions.md §7).
inline Vec3 solid_body_velocity(const Vec3& r, double omega) { return Vec3(-omega * r.y(), omega * r.x(), 0.0); }

}  // namespace cloudfall::ic
