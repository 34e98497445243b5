#include <cloudfall/plugin.hpp>

#include "molecular_eos.hpp"

CLOUDFALL_PLUGIN(cloudfall::plugins::MolecularEos, "molecular", "1.0.0")
