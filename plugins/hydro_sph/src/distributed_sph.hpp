// The sph module on several ranks (docs/mpi.md §3), global smoothing. Each evaluation works on an
// extended gas set: this rank's particles and its halo (the SDK's GasHalo: the other ranks' gas
// within the search radius of this rank's), in particle-ID order, with only this rank's particles
// active (the solver's path for a subset, as with individual time steps, the halo's particles
// entering the sums as neighbours). The global h is the median over the one-rank run's sample of
// particles (every 1/2048th in ID order), each rank computing the d_k of the ones it owns, so it
// is the same h as on one rank. The halo's fields are fetched from their owners: positions,
// masses and h for the density, then rho, h, v, P, c_s and u for the forces. Results: this rank's
// rho and h, and a and du/dt, copied back. The cell list spans the whole gas's box with its count
// (CellGrid), so that its cells, and the order of every neighbour sum, are the one-rank run's: the
// results are bit-identical to one rank's when the gas is in ID order there.
#pragma once

#include <cloudfall/halo.hpp>
#include <cloudfall/state.hpp>

#include <array>
#include <cstdint>
#include <vector>

#include "solver.hpp"

namespace cloudfall::sph {

class DistributedSph {
 public:
  explicit DistributedSph(Solver& solver) : solver_(solver) {}
  void density(State& s);
  void forces(State& s);
  std::size_t halo_size() const { return halo_.size(); }

  // Individual time steps (active_set.hpp): what a one-rank solver keeps per particle, here in this
  // rank's order (the extended set changes at every evaluation): Omega, the neighbour count and
  // the prediction's starting point {rho, h, t, drho/dt} of each particle's last evaluation, and
  // max |mu| of its last forces. The inactive particles' rho and h are predicted from these before
  // the halo is fetched, so that the halo holds them predicted; only the active particles' values
  // come back from the extended set. The limiter's wake-ups of the halo's particles go back to
  // their owners (GasHalo::return_max).
  bool individual() const { return individual_; }
  std::vector<double>& omega() { return omega_local_; }
  std::vector<double>& neighbour_count() { return count_local_; }
  std::vector<double>& mu_max() { return mu_local_; }
  std::array<std::vector<double>*, 4> prediction() { return {&rho_last_, &h_last_, &t_last_, &drho_dt_}; }
  const std::vector<double>& omega() const { return omega_local_; }
  const std::vector<double>& neighbour_count() const { return count_local_; }
  const std::vector<double>& mu_max() const { return mu_local_; }
  std::array<const std::vector<double>*, 4> prediction_of() const { return {&rho_last_, &h_last_, &t_last_, &drho_dt_}; }
  void particles_removed(const std::vector<std::size_t>& kept);

 private:
  // The extended set's positions, masses, IDs and h; ext_of_local_ and halo_at_ map the indices.
  void build_extended(const State& s, double radius);
  void update_sample(const Particles& p);
  void set_active(const ActiveSet& core);

  Solver& solver_;
  GasHalo halo_;
  State ext_;
  std::vector<std::uint32_t> ext_of_local_;  // local index -> extended index
  std::vector<std::uint32_t> ext_of_halo_;   // halo index -> extended index
  std::vector<std::uint32_t> active_index_;
  std::vector<std::uint8_t> active_mask_;
  ActiveSet active_;
  Solver::GlobalSample sample_;
  std::vector<std::int64_t> sample_ids_;      // the global sample's IDs, ascending
  std::vector<std::int64_t> sampled_local_ids_;  // this rank's IDs when the sample was made
  CellGrid grid_;  // the whole gas's box and count
  double radius_factor_ = 1.5;  // the halo radius over the last 2h (grows by 1.2 when a step needs more)
  // Individual time steps (this rank's order), and the extended set's bins and wake-ups.
  bool individual_ = false;
  std::vector<double> omega_local_, count_local_, mu_local_, rho_last_, h_last_, t_last_, drho_dt_;
  std::vector<std::int8_t> bin_ext_, wake_ext_;
};

}  // namespace cloudfall::sph
