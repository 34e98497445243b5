// Library entry point of libcf_gravity_multigrid.so.
#include <cloudfall/plugin.hpp>

#include "multigrid_plugin.hpp"

CLOUDFALL_PLUGIN(cloudfall::plugins::MultigridGravityModule, "multigrid", "1.0.0")
