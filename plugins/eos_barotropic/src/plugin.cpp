#include <cloudfall/plugin.hpp>

#include "barotropic_eos.hpp"

CLOUDFALL_PLUGIN(cloudfall::plugins::BarotropicEos, "barotropic", "1.0.0")
