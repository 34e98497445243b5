// Individual time steps (run.timesteps: individual; docs/timesteps.md): the bins of every particle
// and the integer clock of a cycle. A cycle runs from one full synchronisation to the next; it is
// cut into 2^max_bins ticks, and a particle in bin b takes steps of 2^(max_bins - b) ticks, that
// is cycle / 2^b. A particle's step starts and ends on multiples of its step (the block-step rule),
// except that the limiter may end a step early, on a multiple of the new, shorter step.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cloudfall/active_set.hpp"
#include "cloudfall/particles.hpp"

namespace cloudfall::core {

// Per-particle fields the core declares for individual steps: the bin (written to snapshots, so
// users can see who ran on which step) and the step itself in code time.
inline constexpr const char* kTimeBinField = "TimeBin";
inline constexpr const char* kTimeStepField = "TimeStep";

// Declares those fields on every particle type, and the core's per-gas-particle source rates
// (core_driver.hpp); before the initial conditions allocate.
CLOUDFALL_API void declare_time_step_fields(Particles& p);

class CLOUDFALL_API TimeBins {
 public:
  // Why a bin could not be given (the message names the particle, its limit and what to change).
  struct Refusal {
    bool refused = false;
    ParticleType type = ParticleType::Gas;
    std::size_t index = 0;
    double limit = 0;
  };

  // limiter_levels: log2 of the limiter's factor (0: no limiter).
  void init(const Particles& p, int max_bins, int limiter_levels);
  int max_bins() const { return max_bins_; }
  std::int64_t cycle_ticks() const { return std::int64_t{1} << max_bins_; }
  std::int64_t ticks(int bin) const { return std::int64_t{1} << (max_bins_ - bin); }
  double tick() const { return tick_; }
  double cycle() const { return cycle_; }
  std::int64_t now() const { return now_; }
  bool at_cycle_end() const { return now_ == cycle_ticks(); }

  // A new cycle of this length starts at tick 0 (every particle synchronised). Bins keep their
  // number; assign() gives them their steps in the new cycle.
  void begin_cycle(double length);

  // The view for the particles that start a step now, or end one now (after advance_to).
  ActiveSet starting_view();
  ActiveSet ending_view();
  // Every particle active (the first evaluation): bins not yet known.
  ActiveSet first_view();
  // The tick at which the next step ends, and the move of the clock there.
  std::int64_t next_end() const;
  void advance_to(std::int64_t tick) { now_ = tick; }

  // New bins for the particles that ended their step now (the set of the last ending_view(), or
  // every particle at the start of a cycle): the largest step not above limit[i] (code time; the
  // modules' limits times the integrator's factor), no larger than twice the last step, not more
  // than limiter_levels bins above a neighbour (wake), on a multiple of itself. Returns a refusal
  // for the first particle that would need more than max_bins bins.
  Refusal assign(ParticleType t, const double* limit, bool everyone);
  // The limiter's wake-ups: every inactive gas particle whose wake exceeds its bin moves to the
  // wake's bin now; its step then ends on the next multiple of the new step. f(i, dt_old, dt_new,
  // elapsed) is called for each before its step changes. Clears the wake array. Returns how many.
  template <class F>
  std::size_t apply_wakes(F&& f);

  // The sinks role changed the particles of type t at a sub-step (Module::particles_removed's
  // `kept`: the former indices of the particles that remain, in order; an index at or above the
  // former count is a particle created now). The survivors keep their bins and steps; a new
  // particle's step ends now, so that the next assign() gives it a bin from its limits.
  void keep(ParticleType t, const std::vector<std::size_t>& kept);

  // The particles' bins and steps into / from their TimeBin and TimeStep fields (every type).
  void store(Particles& p) const;
  // (load: each particle's bin is the largest step of the current cycle not above its TimeStep, so
  // that a cycle of another length, after a resume that changed run.end_time, keeps the steps.)
  void load(const Particles& p);

  // Statistics: particles per bin now (index = bin), and over the cycle so far. On several ranks,
  // this rank's own (a replicated type's on rank 0 only, Comm::owns); the caller sums them.
  std::vector<long long> occupancy() const;
  int highest_bin() const;  // the largest bin any particle is in
  long long substeps() const { return substeps_; }
  long long updates() const { return updates_; }
  void count_substep(std::size_t active) {
    ++substeps_;
    updates_ += static_cast<long long>(active);
  }
  void reset_counts() { substeps_ = updates_ = 0; }
  std::size_t total() const;
  double step(ParticleType t, std::size_t i) const { return type_[static_cast<int>(t)].dt[i]; }
  const std::vector<std::int8_t>& bins(ParticleType t) const { return type_[static_cast<int>(t)].bin; }

 private:
  struct Type {
    std::vector<std::int8_t> bin;
    std::vector<std::int64_t> start, end;  // ticks of the current step
    std::vector<double> dt;                // its length in code time
    std::vector<std::uint8_t> mask;
    std::vector<std::uint32_t> index;
  };
  ActiveSet view(bool ending);
  int max_bins_ = 0;
  int limiter_levels_ = 2;
  double cycle_ = 0, tick_ = 0;
  std::int64_t now_ = 0;
  long long substeps_ = 0, updates_ = 0;
  Type type_[particle_type_count];
  std::vector<std::int8_t> wake_;
};

template <class F>
std::size_t TimeBins::apply_wakes(F&& f) {
  Type& g = type_[0];
  std::size_t woken = 0;
  for (std::size_t j = 0; j < g.bin.size(); ++j) {
    const int w = wake_[j];
    if (w > g.bin[j] && g.end[j] > now_) {
      const int b = w > max_bins_ ? max_bins_ : w;
      const std::int64_t step = ticks(b);
      const std::int64_t end = (now_ / step + 1) * step;
      if (end < g.end[j]) {
        const double dt_new = static_cast<double>(end - g.start[j]) * tick_;
        f(j, g.dt[j], dt_new, static_cast<double>(now_ - g.start[j]) * tick_);
        g.end[j] = end;
        g.dt[j] = dt_new;
        ++woken;
      }
      g.bin[j] = static_cast<std::int8_t>(b);
    }
    wake_[j] = INT8_MIN;
  }
  return woken;
}

}  // namespace cloudfall::core
