// A resumed run's particles: the checkpoint's arrays moved into the store whose registered fields
// the modules have just declared.
#pragma once

#include <string>
#include <vector>

#include "cloudfall/particles.hpp"

namespace cloudfall::core {

// The fixed fields of every set, and the gas's own, as member pointers.
using SetField = std::vector<double> ParticleSet::*;
inline constexpr SetField kSetFields[] = {&ParticleSet::x,  &ParticleSet::y,  &ParticleSet::z,  &ParticleSet::vx,
                                          &ParticleSet::vy, &ParticleSet::vz, &ParticleSet::ax, &ParticleSet::ay,
                                          &ParticleSet::az, &ParticleSet::m,  &ParticleSet::h,  &ParticleSet::phi};
using GasField = std::vector<double> Particles::*;
inline constexpr GasField kGasFields[] = {&Particles::rho, &Particles::u, &Particles::dudt,
                                          &Particles::P,   &Particles::cs, &Particles::T};

// Moves every fixed and registered field of `from` (as read from the checkpoint at `source`) into
// `to`. Throws cloudfall::Error naming the source when a field the modules declared is missing
// from it, has another shape, or when it holds a field no module declares now.
void adopt_particles(Particles& from, Particles& to, const std::string& source);

}  // namespace cloudfall::core
