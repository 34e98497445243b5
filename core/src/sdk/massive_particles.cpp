#include "cloudfall/massive_particles.hpp"

#include <algorithm>

namespace cloudfall {

void MassiveParticles::gather(Particles& p) {
  n_gas = p.size();
  n = p.total_size();
  offset_.assign(particle_type_count + 1, 0);
  gathered_ = n != n_gas;
  if (!gathered_) {
    x = p.x.data(), y = p.y.data(), z = p.z.data(), m = p.m.data(), h = p.h.data();
    ax = p.ax.data(), ay = p.ay.data(), az = p.az.data(), phi = p.phi.data();
    std::fill(offset_.begin() + 1, offset_.end(), n);
    return;
  }
  for (auto* v : {&x_, &y_, &z_, &m_, &h_}) v->resize(n);
  for (auto* v : {&ax_, &ay_, &az_, &phi_}) v->assign(n, 0.0);
  std::size_t k = 0;
  for (ParticleType t : all_particle_types) {
    const ParticleSet& q = p.of(t);
    offset_[static_cast<std::size_t>(t)] = k;
    std::copy(q.x.begin(), q.x.end(), x_.begin() + static_cast<std::ptrdiff_t>(k));
    std::copy(q.y.begin(), q.y.end(), y_.begin() + static_cast<std::ptrdiff_t>(k));
    std::copy(q.z.begin(), q.z.end(), z_.begin() + static_cast<std::ptrdiff_t>(k));
    std::copy(q.m.begin(), q.m.end(), m_.begin() + static_cast<std::ptrdiff_t>(k));
    std::copy(q.h.begin(), q.h.end(), h_.begin() + static_cast<std::ptrdiff_t>(k));
    k += q.size();
  }
  offset_[particle_type_count] = k;
  x = x_.data(), y = y_.data(), z = z_.data(), m = m_.data(), h = h_.data();
  ax = ax_.data(), ay = ay_.data(), az = az_.data(), phi = phi_.data();
}

void MassiveParticles::scatter(Particles& p) const {
  if (!gathered_) return;
  for (ParticleType t : all_particle_types) {
    ParticleSet& q = p.of(t);
    const std::size_t k0 = offset_[static_cast<std::size_t>(t)];
    for (std::size_t i = 0; i < q.size(); ++i) {
      q.ax[i] += ax_[k0 + i];
      q.ay[i] += ay_[k0 + i];
      q.az[i] += az_[k0 + i];
      q.phi[i] = phi_[k0 + i];
    }
  }
}

ParticleType MassiveParticles::type_of(std::size_t k) const {
  for (int t = particle_type_count - 1; t >= 0; --t)
    if (k >= offset_[static_cast<std::size_t>(t)] && offset_[static_cast<std::size_t>(t)] < offset_[static_cast<std::size_t>(t) + 1])
      return static_cast<ParticleType>(t);
  return ParticleType::Gas;
}

}  // namespace cloudfall
