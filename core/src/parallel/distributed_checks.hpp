// What a run on several ranks refuses before anything is computed (docs/mpi.md "What runs on
// several ranks").
#pragma once

#include "cloudfall_core/config.hpp"
#include "cloudfall_core/simulation.hpp"

namespace cloudfall::core {

// On more than one rank: every module other than the initial conditions must support distributed
// runs (Module::supports_distributed); throws ConfigError naming each module that cannot, otherwise
// nothing.
void check_distributed_support(const ModuleSet& modules, const RunConfig& config);

}  // namespace cloudfall::core
