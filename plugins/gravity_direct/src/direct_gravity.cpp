#include "direct_gravity.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include <cloudfall/comm.hpp>

#include "distributed_sum.hpp"

namespace cloudfall::plugins {

using direct_gravity::SofteningMode;

ParamSpec DirectGravity::describe() {
  ParamSpec s("direct", "direct-summation self-gravity, cubic-spline softened (Price & Monaghan 2007), O(N^2)");
  s.choice("softening_mode", SofteningMode::Fixed,
           {{"fixed", SofteningMode::Fixed}, {"smoothing_length", SofteningMode::SmoothingLength}},
           "fixed: one softening length for the gas; smoothing_length: eps_i = softening_factor * h_i. Other particle "
           "types (sinks) soften with their own h in both; a pair of different lengths at eps_ij = (eps_i + eps_j)/2");
  s.optional<double>("softening", 0.01,
                     "softening length eps (kernel support 2 eps; Newtonian beyond) of the gas in fixed mode, and of "
                     "another type's particle with h = 0")
      .unit("code")
      .min_exclusive(0.0);
  s.optional<double>("softening_factor", 1.0, "eps_i = softening_factor * h_i in smoothing_length mode")
      .min_exclusive(0.0);
  declare_gravity_time_step(s, "the particle's softening length (gas: softening, or softening_factor * h; other types: h)");
  s.only_with("softening", "softening_mode", "fixed");
  s.only_with("softening_factor", "softening_mode", "smoothing_length");
  return s;
}

DirectGravity::DirectGravity(const Params& p, const RunContext&)
    : mode_(p.get<SofteningMode>("softening_mode")),
      softening_(p.get<double>("softening")),
      softening_factor_(p.get<double>("softening_factor")),
      dt_accuracy_(p.get<double>("dt_accuracy")) {}

void DirectGravity::setup(State& state) {
  seconds_metric_ = state.declare_metric("gravity.direct_seconds", "wall time of the last direct-sum gravity evaluation [s]");
  dt_metric_ = state.declare_metric(gravity_dt_metric, gravity_dt_metric_doc);
}

void DirectGravity::accelerations(State& s) {
  Particles& p = s.particles;
  massive_.gather(p);  // every massive particle of every type (gas only: the gas arrays themselves)
  const std::size_t n = massive_.n;
  eps_.resize(n);
  gx_.resize(n);
  gy_.resize(n);
  gz_.resize(n);
  phi_.resize(n);
  // ε_i: gas softening (fixed) or softening_factor × h_i; every other type its own h (a sink's
  // softening length; h = 0 takes `softening` in the fixed mode, type_softening.hpp). With one
  // length for every particle the fixed loop runs (a gas-only run, bit for bit as before);
  // otherwise the per-particle one, ε_ij = ½(ε_i + ε_j).
  const std::size_t n_gas = massive_.n_gas;
  const bool fixed = mode_ == SofteningMode::Fixed;
  if (mode_ == SofteningMode::SmoothingLength) {
    for (std::size_t i = 0; i < n_gas; ++i) {
      if (!(massive_.h[i] > 0))
        throw Error("gravity direct: softening_mode smoothing_length needs h > 0, a gas particle has h = " +
                    std::to_string(massive_.h[i]) +
                    " (is a hydro module setting h? Without one use softening_mode: fixed)");
      eps_[i] = softening_factor_ * massive_.h[i];
    }
  } else {
    std::fill(eps_.begin(), eps_.begin() + static_cast<std::ptrdiff_t>(n_gas), softening_);
  }
  const gravity_active::TypeSoftening others = gravity_active::type_softening(
      massive_, n_gas, n, fixed ? softening_ : 0.0, fixed ? "direct" : "direct (softening_mode smoothing_length)",
      eps_.data() + n_gas);
  // One mode on every rank (a rank's sinks make its list per-particle; the others must follow).
  const bool uniform = world().min(fixed && others.uniform ? 1.0 : 0.0) > 0;
  if (others.defaulted && !warned_defaulted_ && s.log) {
    s.log->warn(gravity_active::defaulted_softening_message(massive_, n_gas, n, "direct",
                                                            "softening = " + std::to_string(softening_)));
    warned_defaulted_ = true;
  }
  direct_gravity::DirectSumInput in;
  in.x = massive_.x;
  in.y = massive_.y;
  in.z = massive_.z;
  in.m = massive_.m;
  in.eps = eps_.data();
  in.n = n;
  in.mode = uniform ? SofteningMode::Fixed : SofteningMode::SmoothingLength;
  in.eps_fixed = softening_;
  in.G = 1.0;  // code units (docs/physics/initial_conditions.md §1)
  active_.gather(s);
  if (!active_.all()) {  // individual time steps: the active particles' rows only
    in.rows = active_.index().data();
    in.n_rows = active_.index().size();
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (world().distributed()) {
    all_.gather(p, massive_, in.mode == SofteningMode::SmoothingLength ? eps_.data() : nullptr);
    direct_gravity::direct_sum_distributed(in, all_, active_.mask(), gx_.data(), gy_.data(), gz_.data(), phi_.data());
  } else
    direct_gravity::direct_sum(in, gx_.data(), gy_.data(), gz_.data(), phi_.data());
  const auto t1 = std::chrono::steady_clock::now();
  active_.add_gravity(massive_, p, gx_.data(), gy_.data(), gz_.data(), phi_.data());  // active ones only
  // The time step of gravity_time_step.hpp over every massive particle, from this evaluation's
  // gravitational accelerations, with ε_i the particle's own softening length: the kernel's h, half
  // its support (the force is Newtonian beyond 2 ε; docs/physics/gravity.md §4).
  // Individual time steps: each particle's value from its own last evaluation.
  const bool per_particle = !uniform;
  steps_.record(s, active_, gx_.data(), gy_.data(), gz_.data(), per_particle ? eps_.data() : nullptr, softening_);
  if (active_.all())
    dt_limit_ = gravity_time_step(dt_accuracy_, max_acceleration_over_softening(n, gx_.data(), gy_.data(), gz_.data(),
                                                                                per_particle ? eps_.data() : nullptr,
                                                                                softening_));
  else
    dt_limit_ = steps_.dt_limit(dt_accuracy_);
  dt_limit_ = world().min(dt_limit_);  // over every rank's particles
  s.set_metric(seconds_metric_, std::chrono::duration<double>(t1 - t0).count());
  s.set_metric(dt_metric_, dt_limit_);
}

double DirectGravity::dt_limit(const State&) const { return dt_limit_; }

void DirectGravity::dt_limits(const State& s, ParticleType type, double* limit) const {
  steps_.lower(s, type, dt_accuracy_, dt_limit_, limit);
}

// Checkpoints: the time-step limit of the last evaluation, which dt_limit returns at the start of
// the next step, and (individual time steps) each particle's criterion for dt_limits. The softening
// lengths and accelerations are scratch, rebuilt by every evaluation.
void DirectGravity::save_state(ModuleState& record) const {
  record.put("dt_limit", dt_limit_);
  steps_.save(record);
}

void DirectGravity::restore_state(const ModuleState& record) {
  dt_limit_ = record.real("dt_limit");
  steps_.restore(record);
}

}  // namespace cloudfall::plugins
