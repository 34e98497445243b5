// Library entry point of libcf_ic_sphere.so.
#include <cloudfall/plugin.hpp>

#include "sphere_ic.hpp"

CLOUDFALL_PLUGIN(cloudfall::plugins::SphereIC, "sphere", "1.0.0")
