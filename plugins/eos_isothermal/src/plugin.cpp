#include <cloudfall/plugin.hpp>

#include "isothermal_eos.hpp"

CLOUDFALL_PLUGIN(cloudfall::plugins::IsothermalEos, "isothermal", "1.0.0")
