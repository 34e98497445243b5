// Role: self-gravity (or an external field).
#pragma once

#include "cloudfall/module.hpp"

namespace cloudfall {

class CLOUDFALL_API Gravity : public Module {
 public:
  static constexpr Role role = Role::Gravity;
  ~Gravity() override;
  // Adds the gravitational acceleration to a and writes the specific potential phi.
  virtual void accelerations(State& s) = 0;
};

}  // namespace cloudfall
