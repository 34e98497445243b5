// Registration of the `uniform` heating plugin.
#include <cloudfall/plugin.hpp>

#include "uniform_heating.hpp"

CLOUDFALL_PLUGIN(cloudfall::plugins::UniformHeating, "uniform", "1.0.0")
