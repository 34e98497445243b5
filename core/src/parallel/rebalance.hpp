// Rebalancing by measured work (docs/mpi.md §2): at the end of every run.rebalance_every steps
// (global steps: every step ends at a full synchronisation; individual steps: every cycle, once
// the new cycle's bins are given, which travel as TimeBin and TimeStep) the ranks compare the wall time each
// spent computing (its wall time less its time in communication and waiting, Comm::seconds);
// when the busiest exceeds the mean by more than run.rebalance, every particle is weighted by its
// rank's time per particle, and the Morton curve of the decomposition is cut again into pieces of
// equal weight. The particles move with every field, and with the modules' per-particle records
// (Module::save_state, ModuleState::put_particles), as on a resume on another rank count.
#pragma once

#include <chrono>

#include "cloudfall/particles.hpp"
#include "cloudfall_core/simulation.hpp"

namespace cloudfall::core {

// For the particles of every non-replicated type: moves each to rank owner[k] (k over the types
// in order, then the particles of each), keeping their every field; afterwards each type on each
// rank is in ID order. Collective.
void migrate_particles(Particles& p, const std::vector<int>& owner);

// The owner of each of this rank's particles (as migrate_particles takes them) when the Morton
// curve over every rank's particles is cut into world().size() pieces of equal total weight, each
// of this rank's particles weighing `weight`. Collective; the same cut on every rank.
std::vector<int> weighted_owners(const Particles& p, double weight);

class Rebalancer {
 public:
  Rebalancer(double threshold, long long every) : threshold_(threshold), every_(every) {}
  // At the end of a step, on every rank: measures, and when due moves the particles and restores
  // every module's state (their per-particle records with their particles). Returns whether it moved them.
  bool after_step(State& s, ModuleSet& ms, Log& log);
  void restart_clock();  // after work that is not a step's (a snapshot, a checkpoint)
  double last_imbalance() const { return imbalance_; }

 private:
  double threshold_;
  long long every_;
  long long steps_ = 0;
  double imbalance_ = 0;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  double comm0_ = 0;
};

}  // namespace cloudfall::core
