// The SPH physics of ML91 sec. 2: density (eq. 2.3), momentum (eq. 2.2), energy (eq. 2.7),
// viscosity (eqs. 2.4-2.5), conduction (eqs. 2.9-2.10), smoothing lengths and the time step.
// Independent of the plugin machinery so that tests and the benchmark drive it directly.
//
// Hot loops run over sorted particles: along cells of the core's CellList in global mode (one h, a
// uniform search), along the Morton curve of the core's Tree in adaptive mode (each particle's own
// 2h_i, found through its leaf's candidate list, so the cost does not grow with the density contrast;
// docs/tree.md). Inputs are gathered into contiguous scratch arrays once per stage, each particle i
// sums over its neighbours in a fixed order (gather), results are written back to the particle
// store at i's original index.
//
// Individual time steps (active_set.hpp): when s.active() is not all(), density() and forces() still
// rebuild the cell list or tree over every gas particle at the current positions, but compute and
// write only for the active ones, and skip the cells' points and the tree's leaves without one; the
// others enter the sums as neighbours with their stored h, rho, P, c_s and Omega.
#pragma once

#include <cloudfall/neighbours.hpp>
#include <cloudfall/state.hpp>
#include <cloudfall/tree.hpp>
#include <array>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "kernel.hpp"
#include "settings.hpp"

namespace cloudfall::sph {

struct DensityReport {
  double h = 0;                 // global h (global mode) or median h (adaptive)
  double neighbours_median = 0; // median neighbour count (self included, within 2 h_i)
  double neighbours_min = 0, neighbours_max = 0;
  long long unconverged = 0;    // adaptive: particles whose h iteration did not converge
  long long iterations_max = 0; // adaptive: most iterations any particle needed
};

class Solver {
 public:
  explicit Solver(const Settings& s);

  // Fills rho and h (and Omega internally) at the current positions (of the active gas particles
  // of s.active() only, when not all()).
  void density(State& s);
  // Reads P, cs (from the EOS), adds the hydro acceleration to a, sets dudt (of the active gas
  // particles only, when not all()), and runs the time-step limiter when s.active().wake is set.
  // Needs density() first at the same positions.
  void forces(State& s);
  // Courant-with-viscosity and force criteria (docs/physics/sph.md §8).
  double dt_limit(const State& s) const;
  // The same criteria per active gas particle i of s.active(): limit[i] = min(limit[i], dt_i).
  void dt_limits(const State& s, double* limit) const;

  const DensityReport& report() const { return report_; }
  DensityReport& report() { return report_; }

  // On several ranks (distributed_sph.hpp): the particles to compute for, in place of s.active()
  // (this rank's own, the halo's the others), and the global-h median over every rank's sample.
  struct GlobalSample {
    std::vector<std::uint32_t> points;  // this rank's sampled particles (indices into the state's gas)
    std::function<double(std::vector<double>&)> median;  // collective: the median of every rank's values
  };
  void set_active_override(const ActiveSet* a) { active_override_ = a; }
  // Individual time steps on several ranks: the caller predicts the inactive particles' rho and h
  // and keeps what the prediction starts from (in its own order), so density() and forces() do
  // neither; forces() still leaves each active particle's drho/dt in drho_dt() (the set's order).
  void set_external_prediction(bool on) { external_prediction_ = on; }
  const std::vector<double>& drho_dt() const { return drho_dt_; }
  // The prediction of predict_inactive for p's particles with mask[i] == 0, from `last` = {rho, h,
  // t, drho/dt} of each one's last evaluation (nothing when their lengths are not p's).
  void predict_density(Particles& p, const std::uint8_t* mask, double t,
                       const std::array<const std::vector<double>*, 4>& last) const;
  // After the halo's rho, h (into p) and, in adaptive mode, Omega (into omega_by_particle())
  // came from their owners: the sorted copies forces() reads, and the tree's h_max.
  void refresh_neighbour_density(const Particles& p) {
    gather_sorted(p.rho.data(), rho_.data());
    gather_sorted(p.h.data(), h_.data());
    if (adaptive()) {
      gather_sorted(omega_of_.data(), omega_.data());
      tree_.update_h(h_.data());
    }
  }
  // Before an adaptive density of a subset of n particles with no full evaluation of that set
  // before it (several ranks: the extended set changes every step): Omega = 1, count 0 for all.
  void prepare_extended(std::size_t n) {
    omega_of_.assign(n, 1.0);
    count_of_.assign(n, 0);
  }
  std::vector<double>& omega_by_particle() { return omega_of_; }
  void set_global_sample(const GlobalSample* g) { global_sample_ = g; }
  void set_cell_grid(const CellGrid* g) { cell_grid_ = g; }
  // The first h of global mode from the extent of the particles along each axis and their count
  // (initial_h_estimate), for a caller that knows them for a larger set.
  double h_estimate(const double extent[3], std::size_t n) const;
  const ActiveSet& active_of(const State& s) const { return active_override_ ? *active_override_ : s.active(); }
  const Settings& settings() const { return settings_; }
  const CellList& cells() const { return cells_; }
  const Tree& tree() const { return tree_; }
  // The sorted order of the last density(): sorted_order()[k] is the original index of point k
  // (the cell list's in global mode, the tree's in adaptive mode).
  const std::uint32_t* sorted_order() const { return adaptive() ? tree_.order() : cells_.order(); }
  std::size_t sorted_size() const { return adaptive() ? tree_.size() : cells_.size(); }
  double global_h() const { return h_global_; }
  // Omega_i of the grad-h terms (1 in global mode), in sorted_order().
  const std::vector<double>& sorted_omega() const { return omega_; }
  // Bytes held by the solver's scratch (cell list included).
  std::size_t bytes() const;

  // What carries over from one step to the next (checkpoints): the global h, the next global-mode
  // search's first guess (it sets the cell size, hence the order of the density sums), and
  // max_j |mu_ij| of the last forces(), which dt_limit() reads before the next density().
  const std::vector<double>& last_mu_max() const { return mu_max_; }
  void restore_carried(double h_global, std::vector<double> mu_max) {
    h_global_ = h_global;
    mu_max_ = std::move(mu_max);
  }
  // Individual time steps: each particle's Omega and neighbour count from its own last density(),
  // which the first sub-step after a resume reads for the inactive particles.
  bool individual() const { return individual_; }
  const std::vector<double>& omega_by_particle() const { return omega_of_; }
  // Module::particles_removed of the gas: compacts every per-particle array above (a new gas
  // particle, which the sinks role never makes, would get no limit and Omega = 1).
  void particles_removed(const std::vector<std::size_t>& kept) {
    keep_entries(mu_max_, kept, 0.0);
    keep_entries(omega_of_, kept, 1.0);
    keep_entries(count_of_, kept, std::uint32_t{0});
    for (std::vector<double>* a : prediction_arrays()) keep_entries(*a, kept, 0.0);
  }
  std::vector<double> count_by_particle() const { return {count_of_.begin(), count_of_.end()}; }
  void restore_per_particle(std::vector<double> omega, const std::vector<double>& count) {
    omega_of_ = std::move(omega);
    count_of_.assign(count.begin(), count.end());
  }

 private:
  // smoothing.cpp
  double select_global_h(const Particles& p, double h_guess);
  double initial_h_estimate(const Particles& p) const;
  void adaptive_density(State& s);
  // density.cpp
  void global_density(State& s);
  void build_cells(const Particles& p, double cell_size);
  void check_periodic_radius(const Particles& p, double radius) const;
  // forces.cpp
  template <bool Adaptive>
  void force_loop(State& s);
  // Individual time steps: the sorted points of the active gas particles (active_points_), and in
  // adaptive mode the groups among `groups` that hold one (active_groups_).
  void select_active(const ActiveSet& a, const std::vector<Tree::index_t>* groups);
  // timestep.cpp: the limit of particle i alone.
  double particle_dt(const Particles& p, std::size_t i, bool have_mu) const;
  bool adaptive() const { return settings_.smoothing == Smoothing::Adaptive; }
  template <class T>
  void gather_sorted(const T* src, T* dst) const {
    if (adaptive())
      tree_.gather(src, dst);
    else
      cells_.gather(src, dst);
  }

  Settings settings_;
  const ActiveSet* active_override_ = nullptr;
  const GlobalSample* global_sample_ = nullptr;
  const CellGrid* cell_grid_ = nullptr;
  CubicSpline kernel_;
  CellList cells_;
  Tree tree_;
  double h_global_ = 0;
  DensityReport report_;

  // Sorted scratch (index k of cells_.order()).
  std::vector<double> m_, h_, rho_, omega_;
  std::vector<double> vx_, vy_, vz_, P_, cs_, u_;
  std::vector<std::uint32_t> count_;
  std::vector<double> inv_h_, gnorm_;  // adaptive forces: 1/h and sigma/h^(d+2), sorted
  std::vector<double> mu_max_;  // original order: max_j |mu_ij| of the last forces()
  // Original order, each particle's values from its own last density() (individual time steps:
  // an inactive neighbour's Omega, and its neighbour count for the report).
  std::vector<double> omega_of_;
  std::vector<std::uint32_t> count_of_;
  bool individual_ = false;  // the last density() was of a run with individual time steps
  // Original order: each particle's rho, h, time and drho/dt at its own last evaluation (the
  // start of the inactive particles' prediction).
  std::vector<double> rho_last_, h_last_, t_last_, drho_dt_;
  bool external_prediction_ = false;
  void record_evaluated(const State& s);
 public:
  void predict_inactive(State& s);
  // Checkpoints of individual-step runs: the prediction's starting points.
  std::vector<std::vector<double>*> prediction_arrays() { return {&rho_last_, &h_last_, &t_last_, &drho_dt_}; }
  std::vector<const std::vector<double>*> prediction_arrays() const { return {&rho_last_, &h_last_, &t_last_, &drho_dt_}; }
 private:
  std::vector<std::uint32_t> active_points_;  // sorted points of the active particles, ascending
  std::vector<Tree::index_t> active_groups_;  // adaptive: the groups holding an active particle
  std::vector<double> work_;    // per-sample / per-particle scratch
  std::vector<NeighbourBuffer> buffers_;  // one per OpenMP thread
  std::vector<TreeCandidates> candidates_;  // one per OpenMP thread (adaptive mode)
  void prepare_buffers();
  NeighbourBuffer& buffer();
  TreeCandidates& candidates();
};

// Cells are half the search radius wide: a query scans at most 5^3 cells of volume (r/2)^3, 3.7 times
// the kernel's sphere, instead of 3^3 cells of r^3 (6.4 times).
inline constexpr double kCellsPerRadius = 2.0;
// Global mode: the cells are built for a radius 2 h_previous * kSearchMargin, so that the new h
// (within 20% of the last) is found in the same 5^3 cells. The 1e-9 keeps the ratio radius/width
// safely below 2 in floating point.
inline constexpr double kSearchMargin = 1.2;
// Particles sampled for the global h's median of d_k: the median of 2048 samples is within ~1% (in
// quantile) of the full median, and the cost stays a small fraction of a density pass at any N.
inline constexpr std::size_t kMedianSample = 2048;
inline constexpr double kCellSlack = 1.0 + 1e-9;
// Adaptive mode: leaves of at most this many particles (docs/tree.md: the candidate count per
// particle is smallest near 8-16 at 50 neighbours), and a leaf's candidate list made for 2 h_max of
// its particles times this margin, so that the h iteration rarely outgrows it (then it is remade).
inline constexpr int kTreeLeafSize = 12;
// The groups that share one candidate list: nodes of at most this many particles, in practice the
// leaves (measured at N = 1e5, uniform: groups of ~40 particles cost 1.3x more per step than
// leaves, their longer lists costing more to scan than the walks they save).
inline constexpr std::size_t kTreeGroupSize = kTreeLeafSize;
inline constexpr double kTreeMargin = 1.1;

}  // namespace cloudfall::sph
