// Tests of individual time steps (sdk/include/cloudfall/active_set.hpp): an ActiveSet of chosen
// particles, installed in a State with core::StateControl::set_active. The set points into this
// object, which must outlive the State's use of it.
#pragma once

#include <cloudfall/active_set.hpp>
#include <cloudfall/state.hpp>
#include <cloudfall_core/state_control.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <vector>

namespace cloudfall::testing {

class ActiveSelection {
 public:
  // Particle i of type t (n of them) is active when active(i); bin 0, step dt for every particle.
  template <class Pred>
  void select(ParticleType t, std::size_t n, Pred active, double dt = 1.0) {
    Lists& l = lists_[static_cast<int>(t)];
    l.index.clear();
    l.mask.assign(n, 0);
    l.bin.assign(n, 0);
    l.dt.assign(n, dt);
    for (std::size_t i = 0; i < n; ++i)
      if (active(i)) {
        l.mask[i] = 1;
        l.index.push_back(static_cast<std::uint32_t>(i));
      }
  }
  // Individual steps with only the selected particles active (types never selected: none).
  void install(State& s) { set(s, false); }
  // Individual steps with every particle active (the first evaluation, a synchronisation).
  void install_all(State& s) { set(s, true); }
  const std::vector<std::uint8_t>& mask(ParticleType t) const { return lists_[static_cast<int>(t)].mask; }
  const std::vector<std::uint32_t>& index(ParticleType t) const { return lists_[static_cast<int>(t)].index; }

 private:
  struct Lists {
    std::vector<std::uint32_t> index;
    std::vector<std::uint8_t> mask;
    std::vector<std::int8_t> bin;
    std::vector<double> dt;
  };
  void set(State& s, bool everyone) {
    ActiveSet a;
    a.individual = true;
    a.everyone = everyone;
    for (ParticleType t : all_particle_types) {
      Lists& l = lists_[static_cast<int>(t)];
      const std::size_t n = s.particles.of(t).size();
      if (l.mask.size() != n) select(t, n, [](std::size_t) { return false; });
      ActiveSet::Type& at = a.type[static_cast<int>(t)];
      at.index = l.index.data();
      at.count = l.index.size();
      at.mask = l.mask.data();
      at.bin = l.bin.data();
      at.dt = l.dt.data();
    }
    core::StateControl::set_active(s, a);
  }
  Lists lists_[particle_type_count];
};

// A clustered cloud for gravity tests: n_gas gas particles (total mass 1) in four Gaussian clumps of
// different widths plus a sparse halo, and n_sinks sinks and n_dm dark-matter particles among
// them (mass 1e-3 each, softening length 0.005 and 0.02). Gas h between 0.01 and 0.05.
inline void clustered_cloud(Particles& p, std::size_t n_gas, std::size_t n_sinks, std::size_t n_dm, unsigned seed) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double centre[5][3] = {{0, 0, 0}, {0.6, 0.1, -0.2}, {-0.4, 0.5, 0.3}, {0.1, -0.6, 0.4}, {0, 0, 0}};
  const double width[5] = {0.05, 0.1, 0.03, 0.2, 0.8};
  std::int64_t id = 0;
  auto place = [&](ParticleSet& q, std::size_t i) {
    const int c = static_cast<int>(g() % 5);
    q.id[i] = id++;
    q.x[i] = centre[c][0] + width[c] * normal(g);
    q.y[i] = centre[c][1] + width[c] * normal(g);
    q.z[i] = centre[c][2] + width[c] * normal(g);
    q.vx[i] = q.vy[i] = q.vz[i] = 0;
    q.ax[i] = q.ay[i] = q.az[i] = q.phi[i] = 0;
  };
  p.resize(n_gas);
  for (std::size_t i = 0; i < n_gas; ++i) {
    place(p, i);
    p.m[i] = 1.0 / static_cast<double>(n_gas);
    p.h[i] = 0.01 + 0.04 * uniform(g);
  }
  for (auto [t, count, h] : {std::tuple{ParticleType::Sink, n_sinks, 0.005}, std::tuple{ParticleType::DarkMatter, n_dm, 0.02}}) {
    ParticleSet& q = p.of(t);
    q.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      place(q, i);
      q.m[i] = 1e-3;
      q.h[i] = h;
    }
  }
}

// Bit-for-bit equality (so that -0 differs from +0 and a NaN equals itself).
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A set's accelerations and potential, copied.
struct GravityFields {
  std::vector<double> ax, ay, az, phi;
  explicit GravityFields(const ParticleSet& q) : ax(q.ax), ay(q.ay), az(q.az), phi(q.phi) {}
};

// How many particles of q differ in a or phi, bit for bit, from `active` (the mask's 1s) or from
// `inactive` (its 0s).
inline std::size_t gravity_mismatches(const ParticleSet& q, const std::vector<std::uint8_t>& mask,
                                      const GravityFields& active, const GravityFields& inactive) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const GravityFields& w = mask[i] ? active : inactive;
    if (!same_bits(q.ax[i], w.ax[i]) || !same_bits(q.ay[i], w.ay[i]) || !same_bits(q.az[i], w.az[i]) ||
        !same_bits(q.phi[i], w.phi[i]))
      ++bad;
  }
  return bad;
}

// The state before an active-only evaluation as the core leaves it (evaluate_active): the active
// particles' a and phi zeroed; the inactive ones get distinct values (some -0) that must survive.
inline void prepare_active_evaluation(ParticleSet& q, const std::vector<std::uint8_t>& mask) {
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double v = mask[i] ? 0.0 : (i % 7 == 0 ? -0.0 : 0.25 + static_cast<double>(i));
    q.ax[i] = v;
    q.ay[i] = -v;
    q.az[i] = 2 * v;
    q.phi[i] = mask[i] ? 0.0 : -v;
  }
}

// The individual-steps check of a gravity module g on a clustered_cloud of n_gas gas particles, 4
// sinks and 6 dark-matter particles (g.setup is called): a full evaluation with every particle
// active; then one with about 20% of each type active, after prepare_active_evaluation.
struct ActiveGravityReport {
  std::size_t mismatches = 0;        // particles whose a or phi differ bit for bit from what they should be
  std::size_t limit_mismatches = 0;  // dt_limits entries that differ from the full evaluation's (active) or
                                     // were written (inactive)
  double min_limit = 0;              // the smallest dt_limits entry of the full evaluation
  double dt_limit = 0;               // dt_limit after the full evaluation
  double dt_limit_active = 0;        // dt_limit after the active one
  std::size_t active = 0, total = 0;
  // What is wrong ("" when nothing): the active fraction outside (1/6, 1/4), any mismatch, the
  // limits' minimum not dt_limit exactly, or dt_limit changed (the positions did not move).
  std::string problems() const {
    std::string out;
    auto add = [&](bool bad, const std::string& what) {
      if (bad) out += (out.empty() ? "" : "; ") + what;
    };
    add(6 * active <= total || 4 * active >= total, std::to_string(active) + " of " + std::to_string(total) + " active");
    add(mismatches != 0, std::to_string(mismatches) + " particles with another a or phi");
    add(limit_mismatches != 0, std::to_string(limit_mismatches) + " dt_limits entries differ");
    add(!same_bits(min_limit, dt_limit), "min dt_limits != dt_limit");
    add(!same_bits(dt_limit_active, dt_limit), "dt_limit changed by the active evaluation");
    return out;
  }
};

template <class Gravity>
ActiveGravityReport check_active_gravity(Gravity& g, std::size_t n_gas, unsigned seed) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  State s;
  clustered_cloud(s.particles, n_gas, 4, 6, seed);
  g.setup(s);
  const ParticleType types[] = {ParticleType::Gas, ParticleType::Sink, ParticleType::DarkMatter};
  ActiveSelection sel;
  sel.install_all(s);
  g.accelerations(s);
  ActiveGravityReport r;
  r.min_limit = inf;
  std::vector<GravityFields> full, before;
  std::vector<std::vector<double>> limit_full;
  for (ParticleType t : types) {
    full.emplace_back(s.particles.of(t));
    limit_full.emplace_back(s.particles.of(t).size(), inf);
    g.dt_limits(s, t, limit_full.back().data());
    for (double d : limit_full.back()) r.min_limit = std::min(r.min_limit, d);
  }
  r.dt_limit = g.dt_limit(s);
  for (ParticleType t : types) {
    const std::size_t n = s.particles.of(t).size();
    sel.select(t, n, [&](std::size_t i) { return t == ParticleType::Gas ? i % 5 == 2 : i % 3 == 1; });
    r.active += sel.index(t).size();
    r.total += n;
  }
  sel.install(s);
  for (ParticleType t : types) {
    prepare_active_evaluation(s.particles.of(t), sel.mask(t));
    before.emplace_back(s.particles.of(t));
  }
  g.accelerations(s);
  for (std::size_t k = 0; k < 3; ++k) {
    const ParticleSet& q = s.particles.of(types[k]);
    r.mismatches += gravity_mismatches(q, sel.mask(types[k]), full[k], before[k]);
    std::vector<double> limit(q.size(), inf);
    g.dt_limits(s, types[k], limit.data());
    for (std::size_t i = 0; i < limit.size(); ++i)
      if (!same_bits(limit[i], sel.mask(types[k])[i] ? limit_full[k][i] : inf)) ++r.limit_mismatches;
  }
  r.dt_limit_active = g.dt_limit(s);
  return r;
}

// Individual time steps with only sinks active, on their own bins (all of them but the last; no gas):
// g (set up for s) evaluates s with every particle active, then with those only. Returns how many
// particles of the gas and the sinks differ bit for bit from what they should have (the full
// evaluation's a and phi for the active sinks; for every other particle what it had).
template <class Gravity>
std::size_t sinks_only_active_mismatches(Gravity& g, State& s) {
  ActiveSelection sel;
  sel.install_all(s);
  g.accelerations(s);
  ParticleSet& sinks = s.particles.sinks();
  const GravityFields full_gas(s.particles), full_sinks(sinks);
  sel.select(ParticleType::Gas, s.particles.size(), [](std::size_t) { return false; });
  sel.select(ParticleType::Sink, sinks.size(), [&](std::size_t i) { return i + 1 < sinks.size(); });
  sel.install(s);
  prepare_active_evaluation(s.particles, sel.mask(ParticleType::Gas));
  prepare_active_evaluation(sinks, sel.mask(ParticleType::Sink));
  const GravityFields before_gas(s.particles), before_sinks(sinks);
  g.accelerations(s);
  return gravity_mismatches(s.particles, sel.mask(ParticleType::Gas), full_gas, before_gas) +
         gravity_mismatches(sinks, sel.mask(ParticleType::Sink), full_sinks, before_sinks);
}

}  // namespace cloudfall::testing
