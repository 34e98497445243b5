#include "gravity_active.hpp"

#include <cloudfall/comm.hpp>
#include <cloudfall/gravity_time_step.hpp>
#include <cloudfall/module_state.hpp>

#include <algorithm>
#include <cmath>

namespace cloudfall::gravity_active {

std::vector<std::size_t> massive_offsets(const Particles& p) {
  std::vector<std::size_t> off(particle_type_count + 1, 0);
  std::size_t k = 0;
  for (ParticleType t : all_particle_types) {
    off[static_cast<std::size_t>(t)] = k;
    k += p.of(t).size();
  }
  off[particle_type_count] = k;
  return off;
}

void ActiveMassive::gather(const State& s) {
  const ActiveSet& a = s.active();
  const Particles& p = s.particles;
  n_ = p.total_size();
  all_ = a.all();
  index_.clear();
  if (all_) return;
  mask_.assign(n_, 0);
  std::size_t k0 = 0;
  for (ParticleType t : all_particle_types) {
    const std::size_t n = p.of(t).size();
    const std::size_t count = a.count(t, n);
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t i = k0 + a.at(t, k);
      mask_[i] = 1;
      index_.push_back(static_cast<std::uint32_t>(i));
    }
    k0 += n;
  }
}

void ActiveMassive::add_gravity(MassiveParticles& m, Particles& p, const double* gx, const double* gy,
                                const double* gz, const double* phi) const {
  if (all_) {
    m.add_gravity(p, gx, gy, gz, phi);
    return;
  }
  for (std::uint32_t k : index_) {
    m.ax[k] += gx[k];
    m.ay[k] += gy[k];
    m.az[k] += gz[k];
    m.phi[k] = phi[k];
  }
  if (!m.gathered()) return;  // gas only: m's arrays are the gas's own, and only the active ones changed
  // Gathered: scatter() adds every entry to its particle's a and sets its phi; an inactive one adds
  // -0 (x + (-0) = x for every x, -0 and NaN included) and sets the phi it has.
  std::size_t k0 = 0;
  for (ParticleType t : all_particle_types) {
    const ParticleSet& q = p.of(t);
    for (std::size_t i = 0; i < q.size(); ++i) {
      const std::size_t k = k0 + i;
      if (mask_[k]) continue;
      m.ax[k] = m.ay[k] = m.az[k] = -0.0;
      m.phi[k] = q.phi[i];
    }
    k0 += q.size();
  }
  m.scatter(p);
}

void GravitySteps::record(const State& s, const ActiveMassive& a, const double* gx, const double* gy,
                          const double* gz, const double* eps, double eps_all) {
  if (!s.active().individual) return;
  const std::size_t n = a.size();
  if (q_.size() != n) q_.assign(n, 0.0);
  offsets_ = massive_offsets(s.particles);
  auto one = [&](std::size_t i) {
    const double g2 = gx[i] * gx[i] + gy[i] * gy[i] + gz[i] * gz[i];
    const double e = eps ? eps[i] : eps_all;
    q_[i] = g2 / (e * e);
  };
  if (a.all()) {
    for (std::size_t i = 0; i < n; ++i) one(i);
  } else {
    for (std::uint32_t i : a.index()) one(i);
  }
}

double GravitySteps::dt_limit(double eta) const {
  double q_max = 0;
  for (double q : q_) q_max = std::max(q_max, q);
  return gravity_time_step(eta, std::sqrt(q_max));
}

void GravitySteps::lower(const State& s, ParticleType t, double eta, double fallback, double* limit) const {
  const ActiveSet& a = s.active();
  const std::size_t n = s.particles.of(t).size();
  const std::size_t count = a.count(t, n);
  const std::size_t k0 = massive_offsets(s.particles)[static_cast<std::size_t>(t)];
  const bool known = q_.size() == s.particles.total_size();
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = a.at(t, k);
    const double d = known ? gravity_time_step(eta, std::sqrt(q_[k0 + i])) : fallback;
    if (d < limit[i]) limit[i] = d;
  }
}

// Each type's block of q is where the last record (or removal) left it (offsets_): when a sink is
// made, the gas is told first, with the new sink already in p.
void GravitySteps::particles_removed(const Particles&, ParticleType t, const std::vector<std::size_t>& kept) {
  if (q_.empty()) return;
  if (offsets_.size() != particle_type_count + 1 || offsets_.back() != q_.size()) {
    q_.clear();  // not this run's values: start again from no limit, as after a count change
    offsets_.clear();
    return;
  }
  const auto k = static_cast<std::size_t>(t);
  const std::size_t begin = offsets_[k], end = offsets_[k + 1];
  std::vector<double> part(q_.begin() + static_cast<std::ptrdiff_t>(begin), q_.begin() + static_cast<std::ptrdiff_t>(end));
  double q_max = 0;
  for (double q : q_) q_max = std::max(q_max, q);
  // A replicated type (the sinks) changes on every rank alike: its new particles' q is the same
  // everywhere, the largest of every rank's (as on one rank).
  if (Comm::replicated(t)) q_max = world().max(q_max);
  keep_entries(part, kept, q_max);
  if (part.empty()) part.assign(kept.size(), q_max);
  std::vector<double> out(q_.begin(), q_.begin() + static_cast<std::ptrdiff_t>(begin));
  out.insert(out.end(), part.begin(), part.end());
  out.insert(out.end(), q_.begin() + static_cast<std::ptrdiff_t>(end), q_.end());
  q_.swap(out);
  const std::ptrdiff_t shift = static_cast<std::ptrdiff_t>(part.size()) - static_cast<std::ptrdiff_t>(end - begin);
  for (std::size_t u = k + 1; u < offsets_.size(); ++u)
    offsets_[u] = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(offsets_[u]) + shift);
}

// Per type (ModuleState::put_particles), so that each particle's value follows it to whichever rank
// gets it on a resume or a rebalance.
void GravitySteps::save(ModuleState& record) const {
  if (q_.empty() || offsets_.size() != particle_type_count + 1 || offsets_.back() != q_.size()) return;
  for (ParticleType t : all_particle_types) {
    const auto k = static_cast<std::size_t>(t);
    record.put_particles(std::string("gravity_q.") + particle_type_name(t), t,
                         std::vector<double>(q_.begin() + static_cast<std::ptrdiff_t>(offsets_[k]),
                                             q_.begin() + static_cast<std::ptrdiff_t>(offsets_[k + 1])));
  }
}

void GravitySteps::restore(const ModuleState& record) {
  q_.clear();
  offsets_.clear();
  if (record.has("gravity_q")) {  // a checkpoint of an earlier version: one array
    q_ = record.reals("gravity_q");
    return;
  }
  offsets_.push_back(0);
  for (ParticleType t : all_particle_types) {
    const std::string key = std::string("gravity_q.") + particle_type_name(t);
    if (record.has(key)) {
      const std::vector<double>& v = record.reals(key);
      q_.insert(q_.end(), v.begin(), v.end());
    }
    offsets_.push_back(q_.size());
  }
}

}  // namespace cloudfall::gravity_active
