#include "direct_gravity.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

namespace cloudfall::plugins {

using direct_gravity::SofteningMode;

ParamSpec DirectGravity::describe() {
  ParamSpec s("direct", "direct-summation self-gravity, cubic-spline softened (Price & Monaghan 2007), O(N^2)");
  s.choice("softening_mode", SofteningMode::Fixed,
           {{"fixed", SofteningMode::Fixed}, {"smoothing_length", SofteningMode::SmoothingLength}},
           "fixed: one softening length; smoothing_length: eps_ij = (eps_i + eps_j)/2, eps_i = softening_factor * h_i "
           "(other particle types: their own softening length)");
  s.optional<double>("softening", 0.01, "softening length eps (kernel support 2 eps; Newtonian beyond) in fixed mode")
      .unit("code")
      .min_exclusive(0.0);
  s.optional<double>("softening_factor", 1.0, "eps_i = softening_factor * h_i in smoothing_length mode")
      .min_exclusive(0.0);
  s.optional_unset<double>("dt_factor",
                           "if given, limit the step to dt_factor * min_i (eps_i / |g_i|)^(1/2); else no limit")
      .min_exclusive(0.0);
  s.only_with("softening", "softening_mode", "fixed");
  s.only_with("softening_factor", "softening_mode", "smoothing_length");
  return s;
}

DirectGravity::DirectGravity(const Params& p, const RunContext&)
    : mode_(p.get<SofteningMode>("softening_mode")),
      softening_(p.get<double>("softening")),
      softening_factor_(p.get<double>("softening_factor")),
      dt_factor_(p.has("dt_factor") ? p.get<double>("dt_factor") : 0.0) {}

void DirectGravity::setup(State& state) {
  seconds_metric_ = state.declare_metric("gravity.direct_seconds", "wall time of the last direct-sum gravity evaluation [s]");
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
  if (mode_ == SofteningMode::SmoothingLength) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!(massive_.h[i] > 0))
        throw Error("gravity direct: softening_mode smoothing_length needs h > 0, a " +
                    std::string(particle_type_name(massive_.type_of(i))) + " particle has h = " +
                    std::to_string(massive_.h[i]) +
                    " (is a hydro module setting h? Without one use softening_mode: fixed)");
      eps_[i] = i < massive_.n_gas ? softening_factor_ * massive_.h[i] : massive_.h[i];
    }
  } else {
    std::fill(eps_.begin(), eps_.end(), softening_);
  }
  direct_gravity::DirectSumInput in;
  in.x = massive_.x;
  in.y = massive_.y;
  in.z = massive_.z;
  in.m = massive_.m;
  in.eps = eps_.data();
  in.n = n;
  in.mode = mode_;
  in.eps_fixed = softening_;
  in.G = 1.0;  // code units (docs/physics/initial_conditions.md §1)
  const auto t0 = std::chrono::steady_clock::now();
  direct_gravity::direct_sum(in, gx_.data(), gy_.data(), gz_.data(), phi_.data());
  const auto t1 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < n; ++i) {
    massive_.ax[i] += gx_[i];
    massive_.ay[i] += gy_[i];
    massive_.az[i] += gz_[i];
    massive_.phi[i] = phi_[i];
  }
  massive_.scatter(p);
  s.set_metric(seconds_metric_, std::chrono::duration<double>(t1 - t0).count());
}

double DirectGravity::dt_limit(const State& s) const {
  double dt = std::numeric_limits<double>::infinity();
  if (dt_factor_ <= 0 || gx_.size() != s.particles.total_size()) return dt;
  for (std::size_t i = 0; i < gx_.size(); ++i) {
    const double g = std::sqrt(gx_[i] * gx_[i] + gy_[i] * gy_[i] + gz_[i] * gz_[i]);
    if (g > 0) dt = std::min(dt, dt_factor_ * std::sqrt(eps_[i] / g));
  }
  return dt;
}

// Checkpoints: the softening lengths and the gravitational accelerations of the last evaluation,
// which dt_limit reads at the start of the next step (with dt_factor). phi_ is scratch.
void DirectGravity::save_state(ModuleState& record) const {
  record.put("eps", eps_);
  record.put("gx", gx_);
  record.put("gy", gy_);
  record.put("gz", gz_);
}

void DirectGravity::restore_state(const ModuleState& record) {
  eps_ = record.reals("eps");
  gx_ = record.reals("gx");
  gy_ = record.reals("gy");
  gz_ = record.reals("gz");
}

}  // namespace cloudfall::plugins
