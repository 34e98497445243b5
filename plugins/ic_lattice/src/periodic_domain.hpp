// The periodic box of a run assembled from several lattice sections (e.g. the two halves of a Sod tube).
#pragma once

#include <cloudfall/params.hpp>
#include <cloudfall/particles.hpp>

#include <array>
#include <string>

namespace cloudfall::lattice_ic {

// "none" (or "") -> no axis; otherwise any of the letters x, y, z once each ("yz", "xyz").
// Returns false for anything else.
bool parse_periodic_axes(const std::string& text, std::array<bool, 3>& axes);

// The domain after adding a section with box [lo, hi] periodic along `axes` to `existing` (the particles
// made so far and their domain). Per axis:
//  - periodic in the section, not yet in the domain: the axis becomes periodic with the section's extent;
//    the particles made so far must lie inside it;
//  - periodic in both: equal extents stay; extents that abut (one's hi is the other's lo) are joined;
//    anything else is an error;
//  - periodic in the domain only: the section's box must lie inside the domain's extent.
// Returns "" and sets `merged`, or returns what is inconsistent.
std::string merge_domain(const Particles& existing, const std::array<bool, 3>& axes, const Vec3& lo,
                         const Vec3& hi, Domain& merged);

}  // namespace cloudfall::lattice_ic
