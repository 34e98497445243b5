// The domain decomposition (docs/mpi.md §2): particles of every type ordered along a Morton
// (Z-order) curve over their bounding box and cut into world().size() pieces of equal count;
// each rank keeps its piece.
#pragma once

#include <cstdint>
#include <vector>

#include "cloudfall/comm.hpp"
#include "cloudfall/particles.hpp"

namespace cloudfall::core {

// The 63-bit Morton key of (x, y, z) in the box [lo, lo + side)^3: 21 bits per axis, interleaved.
std::uint64_t morton_key(double x, double y, double z, const double lo[3], double side);

// The cube the curve runs through: the bounding box of the particles of every non-replicated type,
// its side the longest extent (times 1 + 1e-9). With `over`, the box of every rank's particles (collective).
struct CurveBox {
  double lo[3];
  double side;
};
CurveBox curve_box(const Particles& p, const Comm* over);

// For particles that every rank holds whole and identically (the initial conditions): keeps this
// rank's piece in every set, in their former order (ParticleSet::keep). The cut depends only on
// the particles and the rank count, so every rank computes the same one without communicating.
// A replicated type (Comm::replicated, the sinks) is not cut: every rank keeps all of it.
// Returns the number of particles (all types) this rank keeps.
std::size_t keep_rank_share(Particles& p, const Comm& comm);

}  // namespace cloudfall::core
