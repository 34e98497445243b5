// Individual time steps (run.timesteps: individual; docs/timesteps.md): which particles an
// evaluation is for. The core's scheduler puts every particle on a power-of-two fraction of the
// cycle (its "bin": step = cycle / 2^bin) and, at each sub-step, makes active the particles whose
// step ends then. Modules read the set through State::active().
//
// The contract for a module of an evaluation stage (density, EOS, forces, gravity, sources) that
// declares supports_individual_steps():
//   - compute, and write a, phi, dudt, rho, h, P, c_s, T and its own fields, only for the active
//     particles; every other particle keeps the values of its own last evaluation (they are read,
//     as neighbours and sources, with their positions and velocities predicted to s.time());
//   - when all() is true (global steps, the first evaluation, a full synchronisation) every
//     particle is active and the index lists may be absent: test all() first;
//   - report per-particle time-step limits through Module::dt_limits.
// Two exceptions make the inactive neighbours current: the hydro predicts (drifts) the density and
// smoothing length of its inactive particles to s.time() before its density stage (as GADGET-2 and
// SWIFT drift them), and the core asks the EOS for every gas particle (all() is true during the EOS
// stage), so that their pressures belong to their predicted rho and u.
// A module that sees neighbours (the hydro) also runs the time-step limiter (Saitoh & Makino 2009):
// for each active particle i it raises wake[j] to at least bin(i) - limiter_levels for every
// neighbour j (raise_wake below), so that no particle's step exceeds 2^limiter_levels times a
// neighbour's; the core moves an inactive particle whose wake exceeds its bin into the new bin at
// once (Durier & Dalla Vecchia 2012).
#pragma once

#include <cstddef>
#include <cstdint>

#include "cloudfall/export.hpp"
#include "cloudfall/particles.hpp"

namespace cloudfall {

struct CLOUDFALL_API ActiveSet {
  struct Type {
    const std::uint32_t* index = nullptr;  // the active particles' indices, ascending
    std::size_t count = 0;                 // how many
    const std::uint8_t* mask = nullptr;    // 1 for an active particle, 0 otherwise (one per particle)
    const std::int8_t* bin = nullptr;      // every particle's bin (its step is cycle / 2^bin)
    const double* dt = nullptr;            // every particle's current step (code time): for an
                                           // active one, the step that ends now
  };
  bool individual = false;  // run.timesteps: individual (bins and steps are known)
  bool everyone = true;     // every particle of every type is active now
  Type type[particle_type_count];
  // The limiter (gas only): null with global steps.
  std::int8_t* wake = nullptr;
  int limiter_levels = 2;  // log2 of run.timestep_limiter

  bool all() const { return everyone; }
  const Type& of(ParticleType t) const { return type[static_cast<int>(t)]; }
  bool active(ParticleType t, std::size_t i) const { return everyone || of(t).mask[i] != 0; }
  bool gas_active(std::size_t i) const { return everyone || type[0].mask[i] != 0; }
  // The number of active particles of type t among n.
  std::size_t count(ParticleType t, std::size_t n) const { return everyone ? n : of(t).count; }
  // The k-th active particle of type t (k < count(t, n)).
  std::size_t at(ParticleType t, std::size_t k) const { return everyone ? k : of(t).index[k]; }

  // The limiter's write for the pair (active i, neighbour j): thread-safe, order-independent (a
  // maximum), so the result does not depend on the thread count.
  void raise_wake(std::size_t i, std::size_t j) const {
    if (!wake) return;
    const int want = type[0].bin[i] - limiter_levels;
    std::int8_t* w = wake + j;
    std::int8_t cur = __atomic_load_n(w, __ATOMIC_RELAXED);
    while (cur < want && !__atomic_compare_exchange_n(w, &cur, static_cast<std::int8_t>(want), true,
                                                      __ATOMIC_RELAXED, __ATOMIC_RELAXED)) {
    }
  }
};

}  // namespace cloudfall
