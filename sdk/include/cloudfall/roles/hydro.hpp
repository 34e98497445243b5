// Role: hydrodynamics. Owns its hot loops (neighbour search and pair sums).
#pragma once

#include "cloudfall/module.hpp"

namespace cloudfall {

class CLOUDFALL_API Hydro : public Module {
 public:
  static constexpr const char* role = "hydro";
  static RoleInfo role_info() {
    return {role, role, "hydro", "hydrodynamics of the gas particles: density, pressure forces, heating", false, 1,
            {Stage::Density, Stage::Forces}, &is_role_instance<Hydro>};
  }
  ~Hydro() override;
  // Which instant: an evaluation happens at t = 0 and at the predicted midpoint of every step
  // (the predictor-corrector's), whose state the stats.csv row of that step reports (energies,
  // rho_max, T range); s.time() is the start of the step during it, the row's `time` its end.
  // Stage::Density: density (and smoothing lengths) of the gas at the current positions.
  virtual void density(State& s) = 0;
  // Stage::Forces (after the EOS has set P and c_s from this density): adds the hydrodynamic
  // acceleration to a; sets dudt to the SPH energy sum (eq. 2.7 without Lambda).
  virtual void forces(State& s) = 0;
  void run_stage(Stage st, State& s) override;
};

}  // namespace cloudfall
