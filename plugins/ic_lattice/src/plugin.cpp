// Library entry point of libcf_ic_lattice.so.
#include <cloudfall/plugin.hpp>

#include "lattice_ic.hpp"

CLOUDFALL_PLUGIN(cloudfall::plugins::LatticeIC, "lattice", "1.0.0")
