// Role: heating (or any explicit source of internal energy that depends on the local state):
// cosmic rays, photoelectric heating, a test source. Composable: a run may list several, and they
// combine with the one cooling module.
#pragma once

#include "cloudfall/module.hpp"

namespace cloudfall {

class CLOUDFALL_API Heating : public Module {
 public:
  static constexpr const char* role = "heating";
  static RoleInfo role_info() {
    return {role, role, "heating", "explicit heating terms added to du/dt (several may be listed)", true, 0,
            {Stage::Sources}, &is_role_instance<Heating>};
  }
  ~Heating() override;
  // Which instant: an evaluation happens at t = 0 and at the predicted midpoint of every step
  // (the predictor-corrector's), whose state the stats.csv row of that step reports (energies,
  // rho_max, T range); s.time() is the start of the step during it, the row's `time` its end.
  // Stage::Sources, the last of each evaluation: add the specific heating rate Gamma (code units of
  // energy per mass per time, >= 0 or < 0 for a loss treated explicitly) of every gas particle to
  // particles.dudt, at the evaluation's rho, u and T. Like the SPH term Q of ML91 eq. 5.1 the sum
  // is held fixed over the step: the integrator's predictor uses it and the cooling module's
  // implicit solve takes it as part of Q. The core books the energy it adds (stats.csv e_rad is
  // the net energy lost: radiated minus heated), so e_tot + e_rad stays conserved.
  virtual void heat(State& s) = 0;
  void run_stage(Stage st, State& s) override;
};

}  // namespace cloudfall
