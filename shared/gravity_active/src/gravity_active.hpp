// Individual time steps for the gravity solvers (sdk/include/cloudfall/active_set.hpp), shared by
// `direct`, `tree` and `multigrid`.
//
// ActiveMassive: s.active() in the order of MassiveParticles' list (gas first, then the other
// types in type order), as a mask and an ascending index list; and add_gravity(), which is
// MassiveParticles::add_gravity for the active particles only (that one adds to and writes every
// entry) and leaves the inactive particles' a and phi bit for bit as they were.
//
// GravitySteps: the per-particle criterion of gravity_time_step.hpp, (2 η ε_i / |g_i|)^½, kept as
// q_i = |g_i|² / ε_i² of each particle's own last evaluation, for Module::dt_limits. Its minimum
// over the particles is bit for bit the module's global limit (the criterion is monotone in q_i,
// and q_i is computed as max_acceleration_over_softening computes it).
#pragma once

#include <cloudfall/massive_particles.hpp>
#include <cloudfall/module_state.hpp>
#include <cloudfall/particles.hpp>
#include <cloudfall/state.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace cloudfall::gravity_active {

// Where each particle type starts in MassiveParticles' list (type number; [particle_type_count]: n).
std::vector<std::size_t> massive_offsets(const Particles& p);

class ActiveMassive {
 public:
  // Reads s.active(). When every particle is active (all()), mask() is null and index() empty.
  void gather(const State& s);
  bool all() const { return all_; }
  std::size_t size() const { return n_; }
  const std::uint8_t* mask() const { return all_ ? nullptr : mask_.data(); }  // 1: active (n entries)
  const std::vector<std::uint32_t>& index() const { return index_; }          // the active entries
  // m.add_gravity(p, gx, gy, gz, phi) (n entries, massive order) for the active entries only.
  void add_gravity(MassiveParticles& m, Particles& p, const double* gx, const double* gy, const double* gz,
                   const double* phi) const;

 private:
  bool all_ = true;
  std::size_t n_ = 0;
  std::vector<std::uint8_t> mask_;
  std::vector<std::uint32_t> index_;
};

class GravitySteps {
 public:
  // After a solve: q_i = g_i² / ε_i² (ε_i = eps[i], or eps_all when eps is null) for the active
  // entries of a (every entry when a.all()). Does nothing unless s.active().individual (global
  // steps keep no per-particle values). A changed particle count starts from q = 0 (no limit).
  void record(const State& s, const ActiveMassive& a, const double* gx, const double* gy, const double* gz,
              const double* eps, double eps_all);
  bool empty() const { return q_.empty(); }
  // The global limit over every particle's last value: gravity_time_step(eta, max_i q_i^½).
  double dt_limit(double eta) const;
  // Module::dt_limits: limit[i] = min(limit[i], gravity_time_step(eta, q_i^½)) for the active
  // particles of type t; without recorded values (global steps, or before the first solve)
  // fallback, the module's dt_limit(), for each of them.
  void lower(const State& s, ParticleType t, double eta, double fallback, double* limit) const;
  // Module::particles_removed: compacts type t's block of q (where the last record left it, so that
  // the other types may have changed in p already). A particle added since (a new sink) gets the
  // largest q of any particle (of any rank, for a replicated type), the shortest step, until its
  // first solve.
  void particles_removed(const Particles& p, ParticleType t, const std::vector<std::size_t>& kept);
  // Checkpoints: per type, "gravity_q.gas", "gravity_q.sinks", ... (put_particles), written only
  // when there are values.
  void save(ModuleState& record) const;
  void restore(const ModuleState& record);

 private:
  std::vector<double> q_;  // massive order
  std::vector<std::size_t> offsets_;  // where each type starts in q_ (massive_offsets), at the last record
};

}  // namespace cloudfall::gravity_active
