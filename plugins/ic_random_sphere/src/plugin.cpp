// Library entry point of libcf_ic_random_sphere.so.
#include <cloudfall/plugin.hpp>

#include "random_sphere_ic.hpp"

CLOUDFALL_PLUGIN(cloudfall::plugins::RandomSphereIC, "random_sphere", "1.0.0")
