// Role: self-gravity (or an external field).
#pragma once

#include "cloudfall/module.hpp"

namespace cloudfall {

class CLOUDFALL_API Gravity : public Module {
 public:
  static constexpr const char* role = "gravity";
  static RoleInfo role_info() {
    return {role, role, "gravity", "self-gravity (or an external field) of every massive particle", false, 1,
            {Stage::Gravity}, &is_role_instance<Gravity>};
  }
  ~Gravity() override;
  // Which instant: an evaluation happens at t = 0 and at the predicted midpoint of every step
  // (the predictor-corrector's), whose state the stats.csv row of that step reports (energies,
  // rho_max, T range); s.time() is the start of the step during it, the row's `time` its end.
  // Stage::Gravity of each evaluation: adds the gravitational acceleration to a and writes the
  // specific potential phi of every massive particle, of every type (particles.massive_sets()).
  virtual void accelerations(State& s) = 0;
  void run_stage(Stage st, State& s) override;
};

}  // namespace cloudfall
