// The run's processes as a module sees them (docs/mpi.md). A run started by `mpirun -np K cloudfall
// run ...` has K ranks, each owning a part of the particles (the core's decomposition); a run
// started without mpirun has one, and every call below is then a no-op returning its argument.
// Plugins never call MPI themselves: what a distributed module needs of the other ranks (a global
// minimum, a sum, every rank's particles for a direct sum) goes through world().
//
// Every call is collective: every rank must make it, in the same order, or the run hangs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "cloudfall/export.hpp"
#include "cloudfall/particles.hpp"

namespace cloudfall {

class CLOUDFALL_API Comm {
 public:
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  bool distributed() const { return size_ > 1; }
  // Particle types that every rank holds whole and identically in a distributed run (docs/mpi.md
  // §2): the sinks, few, and needed by every rank's gas. Every rank updates its copy the same way;
  // rank 0's counts in sums, gathers and files.
  static constexpr bool replicated(ParticleType t) { return t == ParticleType::Sink; }
  // Whether this rank's particles of type t are its own to count, gather and write: every type but
  // a replicated one, whose copy is rank 0's.
  bool owns(ParticleType t) const { return root() || !replicated(t); }

  // Reductions over every rank. The sum of doubles adds the ranks' values in rank order, so its
  // result is the same on every rank (it depends on the rank count only through that order).
  double sum(double v) const;
  long long sum(long long v) const;
  void sum(double* v, std::size_t n) const;  // element-wise, in place
  double min(double v) const;
  double max(double v) const;
  long long max(long long v) const;
  // Every rank's count, in rank order.
  std::vector<std::size_t> counts(std::size_t local) const;
  // The concatenation, in rank order, of every rank's values (any lengths).
  std::vector<double> all_gather(const std::vector<double>& local) const;
  std::vector<std::int64_t> all_gather(const std::vector<std::int64_t>& local) const;
  // Rank 0's value on every rank.
  long long broadcast(long long v) const;
  void barrier() const;
  // Wall time this rank has spent in the calls above and in the halo's (halo.hpp), since the start
  // (seconds): communication and the wait for the slowest rank. 0 on one rank.
  double seconds() const;

 private:
  friend class CommSetup;  // the core, once MPI is initialised
  int rank_ = 0;
  int size_ = 1;
};

// The run's communicator (every rank of the run).
CLOUDFALL_API const Comm& world();

}  // namespace cloudfall
