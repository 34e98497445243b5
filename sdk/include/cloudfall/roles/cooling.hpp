// Role: radiative cooling, integrated implicitly (ML91 sec. 5).
#pragma once

#include "cloudfall/module.hpp"

namespace cloudfall {

class CLOUDFALL_API Cooling : public Module {
 public:
  static constexpr Role role = Role::Cooling;
  ~Cooling() override;
  // The implicit energy update over dt (eq. 5.1). On entry: s.u_start holds u at the start of the
  // step (its temperature is s.eos->T_of_u(u_start, rho)), particles.dudt the SPH heating Q at the
  // midpoint, rho the midpoint density, and T the temperature the EOS gave the midpoint state.
  // On exit: particles.u = u at the end of the step and particles.T its temperature. The core
  // accounts the radiated energy as sum m (u_start + dt Q - u).
  virtual void energy_update(State& s, double dt) = 0;
  // The cooling time rho u / |Lambda - Gamma| (code time units; infinity where nothing cools) of
  // gas at temperature T [K], code density rho and specific energy u (code units), for diagnostics.
  virtual double cooling_time(const State& s, double T, double rho, double u) const = 0;
};

}  // namespace cloudfall
