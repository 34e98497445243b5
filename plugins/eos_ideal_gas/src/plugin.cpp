#include <cloudfall/plugin.hpp>

#include "ideal_gas_eos.hpp"

CLOUDFALL_PLUGIN(cloudfall::plugins::IdealGasEos, "ideal_gas", "1.0.0")
