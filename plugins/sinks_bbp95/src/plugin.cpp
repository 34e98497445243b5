#include <cloudfall/plugin.hpp>

#include "bbp95_sinks.hpp"

CLOUDFALL_PLUGIN(cloudfall::plugins::Bbp95Sinks, "bbp95", "1.0.0")
