// Every built-in role's contract in one include, and the table of built-in roles.
#pragma once

#include <vector>

#include "cloudfall/role.hpp"
#include "cloudfall/roles/cooling.hpp"
#include "cloudfall/roles/diagnostics.hpp"
#include "cloudfall/roles/eos.hpp"
#include "cloudfall/roles/gravity.hpp"
#include "cloudfall/roles/heating.hpp"
#include "cloudfall/roles/hydro.hpp"
#include "cloudfall/roles/initial_conditions.hpp"
#include "cloudfall/roles/integrator.hpp"
#include "cloudfall/roles/sinks.hpp"

namespace cloudfall {

// The built-in roles in the order their sections are resolved and their modules created; within
// a generic stage, modules run in this order too. A new role: its header in roles/ and one line.
inline std::vector<RoleInfo> builtin_roles() {
  return {InitialConditions::role_info(), Eos::role_info(),     Hydro::role_info(),
          Gravity::role_info(),           Heating::role_info(), Cooling::role_info(),
          Sinks::role_info(),             Integrator::role_info(),        Diagnostics::role_info()};
}

}  // namespace cloudfall
