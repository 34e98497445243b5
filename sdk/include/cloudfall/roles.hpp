// Every role's contract in one include.
#pragma once

#include "cloudfall/roles/cooling.hpp"
#include "cloudfall/roles/diagnostics.hpp"
#include "cloudfall/roles/eos.hpp"
#include "cloudfall/roles/gravity.hpp"
#include "cloudfall/roles/hydro.hpp"
#include "cloudfall/roles/initial_conditions.hpp"
#include "cloudfall/roles/integrator.hpp"
