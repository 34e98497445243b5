// Role: hydrodynamics. Owns its hot loops (neighbour search and pair sums).
#pragma once

#include "cloudfall/module.hpp"

namespace cloudfall {

class CLOUDFALL_API Hydro : public Module {
 public:
  static constexpr Role role = Role::Hydro;
  ~Hydro() override;
  // Density (and smoothing lengths) at the current positions.
  virtual void density(State& s) = 0;
  // Adds the hydrodynamic acceleration to a; sets dudt to the SPH energy sum (eq. 2.7 without Lambda).
  virtual void forces(State& s) = 0;
};

}  // namespace cloudfall
