// The softening lengths of the particle types other than gas (sinks, stars, dark matter) for the
// gravity solvers `direct`, `tree` and `multigrid`: each such particle's h is its own gravitational
// softening length (sdk/include/cloudfall/particles.hpp), used by every softening mode.
//
// A particle with h = 0 has no length of its own (a GADGET snapshot's dark matter, for one). A mode
// with a length of its own (`direct` and `tree` with a fixed softening, `multigrid`'s cell width H)
// gives it that length; a mode whose lengths follow h (adaptive) cannot, and refuses it. h < 0 or
// not finite is always an error.
#pragma once

#include <cloudfall/massive_particles.hpp>

#include <cstddef>
#include <string>

namespace cloudfall::gravity_active {

struct TypeSoftening {
  std::size_t defaulted = 0;  // particles with h = 0 that were given `fallback`
  bool uniform = true;        // every length written equals `fallback`
};

// eps[k − k0] = the softening length of massive entry k for k in [k0, k1) (entries that are not gas):
// h[k] when h[k] > 0; `fallback` when h[k] = 0 and fallback > 0. Throws Error naming `module`, the
// particle's type and the fix otherwise.
TypeSoftening type_softening(const MassiveParticles& m, std::size_t k0, std::size_t k1, double fallback,
                             const std::string& module, double* eps);

// "N sinks have h = 0 (no softening length of their own): they use softening X" (empty when none).
std::string defaulted_softening_message(const MassiveParticles& m, std::size_t k0, std::size_t k1,
                                        const std::string& module, const std::string& what);

}  // namespace cloudfall::gravity_active
