// Role: diagnostics run at a cadence (clump finder, profiles, resolution monitors).
#pragma once

#include <string>

#include "cloudfall/module.hpp"

namespace cloudfall {

class CLOUDFALL_API Diagnostics : public Module {
 public:
  static constexpr const char* role = "diagnostics";
  static RoleInfo role_info() {
    return {role, role, "diagnostics", "analysis after each step (resolution monitors, clump finders, profiles)",
            true, 0, {Stage::Analyse}, &is_role_instance<Diagnostics>};
  }
  ~Diagnostics() override;
  // Called after every step (Stage::Analyse), once the step's time and the stats row's quantities
  // are final: a metric set here appears in the same step's stats.csv row. The module decides its
  // own cadence. output_dir is the run's folder (also s.output_dir()).
  virtual void analyse(State& s, const std::string& output_dir) = 0;
  void run_stage(Stage st, State& s) override;
};

}  // namespace cloudfall
