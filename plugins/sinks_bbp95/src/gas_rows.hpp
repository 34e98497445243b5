// Gas particles of every rank in one table, in particle-ID order (the order of a one-rank run), for
// the sinks' serial decisions: the particles accreted at this update, and the gas around the
// creation candidates (README.md, "Several ranks"). On one rank it is a copy of the rows given.
#pragma once

#include <cloudfall/particles.hpp>
#include <cloudfall/state.hpp>

#include <cstdint>
#include <vector>

namespace cloudfall::sinks {

struct GasRows {
  std::vector<std::int64_t> id;
  std::vector<int> rank;            // the owner
  std::vector<std::size_t> index;   // the particle's index on its owner
  std::vector<double> x, y, z, vx, vy, vz, ax, ay, az, m, h, u, phi, rho;
  std::vector<double> tag;          // the caller's value for each row
  std::vector<std::uint8_t> active; // its step ends now (ActiveSet::gas_active)
  std::size_t size() const { return id.size(); }
};

// Collective: the rows `local` (indices of this rank's gas, with tag[k] for local[k]) of every rank,
// sorted by ID.
GasRows gather_gas(const Particles& p, const ActiveSet& act, const std::vector<std::size_t>& local,
                   const std::vector<double>& tag);

}  // namespace cloudfall::sinks
