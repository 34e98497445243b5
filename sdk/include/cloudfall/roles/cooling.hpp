// Role: radiative cooling, integrated implicitly (ML91 sec. 5).
#pragma once

#include "cloudfall/module.hpp"

namespace cloudfall {

class CLOUDFALL_API Cooling : public Module {
 public:
  static constexpr const char* role = "cooling";
  static RoleInfo role_info() {
    return {role, role, "cooling", "radiative cooling, one module solved implicitly over the step (ML91 sec. 5); explicit terms go in heating",
            true, 1, {}, &is_role_instance<Cooling>};
  }
  ~Cooling() override;
  // Which instant: the energy update runs once per step, after the midpoint evaluation; the
  // stats.csv row pairs the midpoint energies with e_rad at the same instant (half of this step's
  // loss added), so e_tot + e_rad of one row is conserved. Metrics set here describe this step.
  // The implicit energy update over dt (eq. 5.1), called by the integrator's Driver::energy_update.
  // On entry: u_start[i] is u at the start of the step (its temperature is
  // s.eos->T_of_u(u_start[i], rho[i])), particles.dudt the explicit heating Q at the midpoint (the
  // SPH sum plus every heating module's rate), rho the midpoint density, and T the temperature the
  // EOS gave the midpoint state. On exit: particles.u = u at the end of the step and particles.T
  // its temperature. The core accounts the radiated energy as sum m (u_start + dt Q - u).
  // One cooling module per run: its solve is implicit in the whole net rate (heating terms that
  // are functions of rho and T belong to the heating role, treated explicitly like Q).
  virtual void energy_update(State& s, const double* u_start, double dt) = 0;
  // Individual time steps: the same update for the active gas particles of s.active() only,
  // particle i over its own step dt[i] (dt indexed by particle, like u_start); particles.dudt holds
  // each one's explicit rate averaged over its step. The others' u and T must not change. The
  // default refuses (a module that implements it also says supports_individual_steps()).
  virtual void energy_update(State& s, const double* u_start, const double* dt);
  // The cooling time rho u / |Lambda - Gamma| (code time units; infinity where nothing cools) of
  // gas at temperature T [K], code density rho and specific energy u (code units), for diagnostics.
  virtual double cooling_time(const State& s, double T, double rho, double u) const = 0;
};

}  // namespace cloudfall
