// Lagrangian radii: the radius about a centre inside which a given fraction of the mass lies.
#pragma once

#include <vector>

namespace example {

// For each fraction f in (0, 1], the smallest particle radius r_k (about the centre) such that
// the particles with r <= r_k hold at least f of the total mass. Particles are points: the radii
// are those of particles, no interpolation.
std::vector<double> lagrangian_radii(const std::vector<double>& radius, const std::vector<double>& mass,
                                     const std::vector<double>& fractions);

}  // namespace example
