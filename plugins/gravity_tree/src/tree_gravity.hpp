// `tree`: Barnes–Hut self-gravity with quadrupole moments and a group walk (docs/physics/gravity.md §5),
// G = 1 in code units.
#pragma once

#include <cloudfall/gravity_time_step.hpp>
#include <cloudfall/all_massive.hpp>
#include <cloudfall/massive_particles.hpp>
#include <cloudfall/params.hpp>
#include <cloudfall/roles/gravity.hpp>

#include <limits>
#include <vector>

#include "gravity_active.hpp"
#include "type_softening.hpp"
#include "tree_walk.hpp"

namespace cloudfall::plugins {

class TreeGravity final : public Gravity {
 public:
  static ParamSpec describe();
  TreeGravity(const Params& params, const RunContext& context);

  void setup(State& state) override;
  void accelerations(State& state) override;
  double dt_limit(const State& state) const override;
  // Individual time steps: (2 η ε_i / |g_i|)^½ of each active particle's own last evaluation.
  void dt_limits(const State& state, ParticleType type, double* limit) const override;
  // With some particles inactive, the tree is built over every massive particle and only the
  // groups holding an active one are walked, for the active ones only.
  bool supports_individual_steps() const override { return true; }
  // On several ranks the walk over every rank's particles (walk_distributed); sinks not yet.
  bool supports_distributed() const override { return true; }
  // Individual steps' per-particle criteria follow the sinks role's removals (gravity_active.hpp).
  void particles_removed(State& s, ParticleType t, const std::vector<std::size_t>& kept) override {
    steps_.particles_removed(s.particles, t, kept);
  }
  void save_state(ModuleState& record) const override;
  void restore_state(const ModuleState& record) override;

  const tree_gravity::WalkOptions& options() const { return options_; }
  const tree_gravity::TreeGravitySolver& solver() const { return solver_; }

 private:
  tree_gravity::WalkOptions options_;
  double dt_accuracy_;  // η of the time step (2 η ε_i / |g_i|)^½; 0: no limit
  double dt_limit_ = std::numeric_limits<double>::infinity();  // that limit at the last evaluation
  bool relative_ = false;      // opening: relative
  bool warned_global_h_ = false;  // the adaptive-softening-with-global-h warning was given
  bool warned_defaulted_ = false;  // said once: particles of other types with h = 0 take `softening`
  std::vector<double> a_old_;  // relative: |g| of every massive particle at the last evaluation (massive order)
  std::vector<double> eps_, gx_, gy_, gz_, phi_;               // scratch
  MassiveParticles massive_;
  AllMassive all_;  // several ranks: every rank's particles, in the one-rank order
  std::vector<double> all_gx_, all_gy_, all_gz_, all_phi_, all_rho_;
  std::vector<std::uint8_t> active_mask_;  // several ranks: this rank's active particles' gathered places
  std::vector<std::uint32_t> active_rows_;
  void walk_distributed(State& s, const tree_gravity::Sources& local, tree_gravity::WalkOptions& opt, bool adaptive);
  gravity_active::ActiveMassive active_;
  gravity_active::GravitySteps steps_;
  tree_gravity::TreeGravitySolver solver_;
  MetricHandle seconds_metric_, dt_metric_, interactions_metric_;
};

}  // namespace cloudfall::plugins
