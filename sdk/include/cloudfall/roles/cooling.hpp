// Role: radiative cooling, integrated implicitly (ML91 sec. 5).
#pragma once

#include "cloudfall/module.hpp"

namespace cloudfall {

class CLOUDFALL_API Cooling : public Module {
 public:
  static constexpr Role role = Role::Cooling;
  ~Cooling() override;
  // The implicit energy update over dt (eq. 5.1). On entry: s.u_start holds u at the start of the
  // step, particles.dudt the SPH heating Q at the midpoint, rho the midpoint density, T the
  // temperature at the start of the step. On exit: particles.u = u at the end of the step and
  // particles.T its temperature. The core accounts the radiated energy from the difference.
  virtual void energy_update(State& s, double dt) = 0;
};

}  // namespace cloudfall
