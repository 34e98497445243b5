// The gas of other ranks near this rank's own (docs/mpi.md §3): what a module with neighbours
// (the hydro) needs of the others, without calling MPI. find() selects, on every rank, its gas
// particles within `radius` of another rank's gas (a superset: those in the cells of a 32^3 grid
// within the radius of the other rank's occupied cells) and sends their identities; fetch() then brings any per-particle values of those particles from their owners.
// On one rank the halo is empty and both calls return at once. Both are collective.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "cloudfall/export.hpp"
#include "cloudfall/particles.hpp"

namespace cloudfall {

class CLOUDFALL_API GasHalo {
 public:
  // Every other rank's gas particle within radius of this rank's gas (and some a little further:
  // the selection is by grid cells), in the order
  // (owner rank, owner's index). Open boundaries only (a periodic axis throws Error).
  void find(const Particles& p, double radius);
  std::size_t size() const { return received_; }
  double radius() const { return radius_; }
  // halo[k * components + c] = the owner's local[i * components + c] for halo particle k.
  void fetch(const double* local, double* halo, int components = 1) const;
  void fetch(const std::int64_t* local, std::int64_t* halo) const;
  // The reverse, for values the halo's users computed for the halo's particles: local[i] = max(local[i],
  // halo[k]) on the owner, for every halo particle k of every rank that is its particle i (the time-step
  // limiter's wake-ups, active_set.hpp).
  void return_max(const double* halo, double* local) const;

 private:
  std::vector<std::uint32_t> send_index_;     // local indices sent, grouped by destination rank
  std::vector<int> send_counts_, recv_counts_;  // per rank, in particles
  std::size_t received_ = 0;
  double radius_ = 0;
};

}  // namespace cloudfall
