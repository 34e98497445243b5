// `multigrid`: self-gravity by the two-box multigrid scheme of ML91 §6 (multigrid_gravity.hpp), G = 1 in
// code units. Adds to the accelerations, writes the potential (docs/physics/multigrid.md §1, gravity.md §1), and reports its solve
// statistics as per-step metrics (stats.csv columns gravity.*).
#pragma once

#include <cloudfall/gravity_time_step.hpp>
#include <cloudfall/all_massive.hpp>
#include <cloudfall/massive_particles.hpp>
#include <cloudfall/params.hpp>
#include <cloudfall/roles/gravity.hpp>

#include <limits>
#include <vector>

#include "gravity_active.hpp"
#include "multigrid_gravity.hpp"
#include "sink_coupling.hpp"
#include "type_softening.hpp"

namespace cloudfall::plugins {

class MultigridGravityModule final : public Gravity {
 public:
  static ParamSpec describe();
  MultigridGravityModule(const Params& params, const RunContext& context);

  void setup(State& state) override;
  void accelerations(State& state) override;
  void finish(State& state) override;
  double dt_limit(const State& state) const override;
  // Individual time steps: (2 η H / |g_i|)^½ of each active particle's own last evaluation.
  void dt_limits(const State& state, ParticleType type, double* limit) const override;
  // With some particles inactive, the grid solve is the same (every particle's mass) and only the
  // active particles get a and phi interpolated.
  bool supports_individual_steps() const override { return true; }
  // On several ranks every rank solves on every rank's particles (AllMassive, in the one-rank order:
  // the same grid, bit for bit) and keeps its own particles' field, the sinks' on every rank.
  bool supports_distributed() const override { return true; }
  // Individual steps' per-particle criteria follow the sinks role's removals (gravity_active.hpp).
  void particles_removed(State& s, ParticleType t, const std::vector<std::size_t>& kept) override {
    steps_.particles_removed(s.particles, t, kept);
  }
  void save_state(ModuleState& record) const override;
  void restore_state(const ModuleState& record) override;

  const mg::Settings& settings() const { return gravity_.settings(); }
  const mg::SolveStats& last_stats() const { return last_; }

 private:
  static mg::Settings settings_from(const Params& p);
  // The solve: every massive particle on the grid (no sinks), or the others on the grid and the
  // sinks coupled directly (sink_coupling.hpp). Leaves g in gx_, gy_, gz_ (massive order).
  void solve_all(State& s);
  void solve_distributed(State& s);
  void solve_with_sinks(State& s);
  struct Source {  // massive particles (this rank's, or every rank's gathered)
    std::size_t n;
    const double *x, *y, *z, *m, *h;
    const std::uint8_t* mask;  // the active ones (null: all)
  };
  void field_with_sinks(State& s, const Source& src, std::size_t k0, std::size_t k1, std::size_t local_k0, double* gx,
                        double* gy, double* gz, double* phi, double* eps);
  void finish_solve(State& s);
  void report(State& s);
  mg::MultigridGravity gravity_;
  double dt_accuracy_;  // η of the time step (2 η H / |g_i|)^½; 0: no limit
  double dt_limit_ = std::numeric_limits<double>::infinity();  // that limit at the last solve
  std::vector<double> gx_, gy_, gz_;  // the last solve's accelerations (scratch, added to a)
  std::vector<double> phi_;            // individual time steps, sinks: the potential (scratch)
  // Sinks: the grid's particles (x, y, z, m, h), their g and phi, the sinks' lengths and g, phi,
  // every particle's time-step length (H or the sink's) and the grid's active mask (scratch).
  std::vector<double> grid_x_, grid_y_, grid_z_, grid_m_, grid_h_, grid_gx_, grid_gy_, grid_gz_, grid_phi_;
  std::vector<double> sink_eps_, sink_gx_, sink_gy_, sink_gz_, sink_phi_, eps_;
  std::vector<std::uint8_t> grid_active_;
  mg::SinkCoupling sink_coupling_;
  bool warned_defaulted_ = false;  // said once: sinks with h = 0 take H
  mg::SolveStats last_;
  long long solves_ = 0, unconverged_ = 0;
  double sum_work_ = 0, sum_time_ = 0, sum_cycles_ = 0;
  MassiveParticles massive_;
  AllMassive all_;  // several ranks: every rank's particles
  std::vector<double> all_gx_, all_gy_, all_gz_, all_phi_, all_eps_;
  std::vector<std::uint8_t> all_mask_;  // this rank's active particles' gathered places
  std::vector<std::uint32_t> all_rows_;
  gravity_active::ActiveMassive active_;
  gravity_active::GravitySteps steps_;
  struct Metrics {
    MetricHandle cycles_coarse, cycles_fine, work_sweeps, H, fine_cells, coarse_vertices, outliers, converged, warm, seconds, dt;
    MetricHandle fine_origin[3], fine_n[3], coarse_origin[3];
  } metrics_;
};

}  // namespace cloudfall::plugins
