// Every rank's massive particles on every rank (docs/mpi.md §3), for a gravity solver that works on
// the whole set (direct summation, the multigrid's snug grid): gathered in the order of a one-rank
// run, gas first, then each type, each by particle ID (the order the initial conditions make them
// in), so that a solver summing in index order gives the one-rank result bit for bit. On one rank it
// is a copy. A replicated type (Comm::replicated, the sinks), which every rank holds whole, enters
// once, from rank 0; every rank's copy has its row (rows, mask), so every rank computes the forces
// on it, the same on each. Memory: five doubles per particle of the run on every rank.
#pragma once

#include <cstdint>
#include <vector>

#include "cloudfall/export.hpp"
#include "cloudfall/massive_particles.hpp"
#include "cloudfall/particles.hpp"

namespace cloudfall {

class CLOUDFALL_API AllMassive {
 public:
  // Collective. local: this rank's massive particles (MassiveParticles::gather of p); length: a
  // per-particle length of each of them (h, or a softening), or null.
  void gather(const Particles& p, const MassiveParticles& local, const double* length = nullptr);
  std::size_t n = 0;                  // every rank's massive particles
  std::vector<double> x, y, z, m, length;
  std::vector<std::uint32_t> rows;    // rows[k]: place of this rank's k-th massive particle
  std::vector<std::uint32_t> sorted_rows;  // the same, ascending
  std::vector<std::uint8_t> mask;     // 1 at this rank's particles

  // Collective: another per-particle array of this rank's massive particles (one value each, in the
  // order of the MassiveParticles given to gather) in the gathered order.
  std::vector<double> gather_values(const double* local) const;
  // Individual time steps: the gathered places of this rank's particles k with active[k] != 0 (all
  // of them when active is null), as a mask over the n places and as an ascending list.
  void active_rows(const std::uint8_t* active, std::vector<std::uint8_t>& mask_out,
                   std::vector<std::uint32_t>& rows_out) const;
  // out[k] = all[rows[k]] for this rank's particles.
  void pick(const double* all, double* out) const {
    for (std::size_t k = 0; k < rows.size(); ++k) out[k] = all[rows[k]];
  }

 private:
  std::vector<std::size_t> order_;    // gathered place -> index in the ranks' concatenation
  std::vector<std::size_t> contributed_;  // this rank's entries in the gather (not a replicated copy)
};

}  // namespace cloudfall
