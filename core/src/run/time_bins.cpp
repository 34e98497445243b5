#include "time_bins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cloudfall/comm.hpp"
#include "core_driver.hpp"

namespace cloudfall::core {

void declare_time_step_fields(Particles& p) {
  for (ParticleType t : all_particle_types) {
    ParticleSet& set = p.of(t);
    set.declare({kTimeBinField, 1, "1", "individual steps: the particle's time bin (its step is the cycle / 2^bin)", true});
    set.declare({kTimeStepField, 1, "code_time", "individual steps: the particle's current time step", true});
  }
  p.declare({kSourceRateField, 1, "code_specific_energy/code_time",
             "individual steps: du/dt from the heating sources at the last evaluation", false});
  p.declare({kSourceRateStartField, 1, "code_specific_energy/code_time",
             "individual steps: du/dt from the heating sources at the start of the step", false});
}

void TimeBins::init(const Particles& p, int max_bins, int limiter_levels) {
  max_bins_ = max_bins;
  limiter_levels_ = limiter_levels;
  for (ParticleType t : all_particle_types) {
    Type& d = type_[static_cast<int>(t)];
    const std::size_t n = p.of(t).size();
    d.bin.assign(n, 0);
    d.start.assign(n, 0);
    d.end.assign(n, 0);
    d.dt.assign(n, 0.0);
    d.mask.assign(n, 0);
    d.index.clear();
  }
  wake_.assign(p.size(), INT8_MIN);
  now_ = 0;
}

void TimeBins::begin_cycle(double length) {
  cycle_ = length;
  tick_ = length / static_cast<double>(cycle_ticks());
  now_ = 0;
}

std::size_t TimeBins::total() const {
  std::size_t n = 0;
  for (ParticleType t : all_particle_types)
    if (world().owns(t)) n += type_[static_cast<int>(t)].bin.size();
  return n;
}

void TimeBins::keep(ParticleType t, const std::vector<std::size_t>& kept) {
  // keep_entries leaves an empty array empty: the first particle of a type starts it here.
  auto compact = [&](auto& v, auto fill) {
    keep_entries(v, kept, fill);
    if (v.size() != kept.size()) v.assign(kept.size(), fill);
  };
  Type& d = type_[static_cast<int>(t)];
  compact(d.bin, static_cast<std::int8_t>(max_bins_));
  compact(d.start, now_);
  compact(d.end, now_);
  compact(d.dt, 0.0);
  d.mask.assign(kept.size(), 0);
  d.index.clear();
  if (t == ParticleType::Gas) compact(wake_, static_cast<std::int8_t>(INT8_MIN));
}

ActiveSet TimeBins::view(bool ending) {
  ActiveSet a;
  a.individual = true;
  a.limiter_levels = limiter_levels_;
  a.wake = limiter_levels_ > 0 && !wake_.empty() ? wake_.data() : nullptr;
  std::size_t active = 0, all = 0;
  for (int t = 0; t < particle_type_count; ++t) {
    Type& d = type_[t];
    const std::size_t n = d.bin.size();
    d.index.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const bool on = ending ? d.end[i] == now_ : d.start[i] == now_;
      d.mask[i] = on ? 1 : 0;
      if (on) d.index.push_back(static_cast<std::uint32_t>(i));
    }
    ActiveSet::Type& v = a.type[t];
    v.index = d.index.data();
    v.count = d.index.size();
    v.mask = d.mask.data();
    v.bin = d.bin.data();
    v.dt = d.dt.data();
    active += d.index.size();
    all += n;
  }
  a.everyone = active == all;
  return a;
}

ActiveSet TimeBins::starting_view() { return view(false); }
ActiveSet TimeBins::ending_view() { return view(true); }

ActiveSet TimeBins::first_view() {
  ActiveSet a = view(true);  // tick 0, every end 0: everyone
  a.wake = nullptr;          // no bins yet: nothing to limit
  return a;
}

std::int64_t TimeBins::next_end() const {
  std::int64_t e = std::numeric_limits<std::int64_t>::max();
  for (const Type& d : type_)
    for (std::int64_t x : d.end)
      if (x > now_ && x < e) e = x;
  return e == std::numeric_limits<std::int64_t>::max() ? cycle_ticks() : e;
}

TimeBins::Refusal TimeBins::assign(ParticleType t, const double* limit, bool everyone) {
  Type& d = type_[static_cast<int>(t)];
  const bool gas = t == ParticleType::Gas;
  Refusal r;
  const std::size_t count = everyone ? d.bin.size() : d.index.size();
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = everyone ? k : d.index[k];
    const double L = limit[i];
    // The smallest bin whose step does not exceed the limit (ties within round-off go up).
    int b = 0;
    while (b <= max_bins_ && cycle_ / std::ldexp(1.0, b) > L * (1 + 1e-12)) ++b;
    if (b > max_bins_) {
      if (!r.refused) r = {true, t, i, L};
      b = max_bins_;
    }
    // At most twice the last step (a step grows by one bin at a time).
    if (d.dt[i] > 0)
      while (b < max_bins_ && cycle_ / std::ldexp(1.0, b) > 2 * d.dt[i] * (1 + 1e-12)) ++b;
    // The limiter: no more than limiter_levels bins above a neighbour.
    if (gas && limiter_levels_ > 0 && wake_[i] > b) b = std::min<int>(wake_[i], max_bins_);
    // The block-step rule: the step starts on a multiple of itself.
    while (b < max_bins_ && now_ % ticks(b) != 0) ++b;
    d.bin[i] = static_cast<std::int8_t>(b);
    d.start[i] = now_;
    d.end[i] = now_ + ticks(b);
    d.dt[i] = static_cast<double>(ticks(b)) * tick_;
  }
  return r;
}

void TimeBins::store(Particles& p) const {
  for (ParticleType t : all_particle_types) {
    ParticleSet& set = p.of(t);
    if (set.empty() || !set.has_field(kTimeBinField)) continue;
    const Type& d = type_[static_cast<int>(t)];
    double* bin = set.field(kTimeBinField);
    double* dt = set.field(kTimeStepField);
    for (std::size_t i = 0; i < set.size(); ++i) {
      bin[i] = d.bin[i];
      dt[i] = d.dt[i];
    }
  }
}

void TimeBins::load(const Particles& p) {
  for (ParticleType t : all_particle_types) {
    const ParticleSet& set = p.of(t);
    if (set.empty() || !set.has_field(kTimeBinField)) continue;
    Type& d = type_[static_cast<int>(t)];
    const double* bin = set.field(kTimeBinField);
    const double* dt = set.field(kTimeStepField);
    for (std::size_t i = 0; i < set.size(); ++i) {
      int b = static_cast<int>(bin[i]);
      while (b > 0 && cycle_ / std::ldexp(1.0, b - 1) <= dt[i] * (1 + 1e-12)) --b;
      while (b < max_bins_ && cycle_ / std::ldexp(1.0, b) > dt[i] * (1 + 1e-12)) ++b;
      d.bin[i] = static_cast<std::int8_t>(b);
      d.start[i] = 0;
      d.end[i] = ticks(b);
      d.dt[i] = static_cast<double>(d.end[i]) * tick_;
    }
  }
}

int TimeBins::highest_bin() const {
  int b = 0;
  for (const Type& d : type_)
    for (std::int8_t x : d.bin) b = x > b ? x : b;
  return b;
}

std::vector<long long> TimeBins::occupancy() const {
  std::vector<long long> n(static_cast<std::size_t>(max_bins_) + 1, 0);
  for (ParticleType t : all_particle_types)
    if (world().owns(t))
      for (std::int8_t b : type_[static_cast<int>(t)].bin) ++n[static_cast<std::size_t>(b)];
  return n;
}

}  // namespace cloudfall::core
