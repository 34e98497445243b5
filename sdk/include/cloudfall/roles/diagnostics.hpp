// Role: diagnostics run at a cadence (clump finder, profiles, resolution monitors).
#pragma once

#include <string>

#include "cloudfall/module.hpp"

namespace cloudfall {

class CLOUDFALL_API Diagnostics : public Module {
 public:
  static constexpr Role role = Role::Diagnostics;
  ~Diagnostics() override;
  // Called after every step; the module decides its own cadence. output_dir is the run's folder.
  virtual void analyse(State& s, const std::string& output_dir) = 0;
};

}  // namespace cloudfall
