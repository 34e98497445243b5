#include <cloudfall/plugin.hpp>

#include "h2_co_cooling.hpp"

CLOUDFALL_PLUGIN(cloudfall::plugins::H2CoCooling, "h2_co", "1.0.0")
