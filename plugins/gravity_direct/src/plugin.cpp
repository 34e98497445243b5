// Library entry point of libcf_gravity_direct.so.
#include <cloudfall/plugin.hpp>

#include "direct_gravity.hpp"

CLOUDFALL_PLUGIN(cloudfall::plugins::DirectGravity, "direct", "1.0.0")
