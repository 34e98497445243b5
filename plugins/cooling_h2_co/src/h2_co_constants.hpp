// Physical constants used by the H2/CO cooling (cgs), from the SDK's units.hpp.
#pragma once

#include <cloudfall/units.hpp>

namespace cloudfall::cooling::constants {

inline constexpr double k_boltzmann = cloudfall::constants::k_B;  // erg/K
inline constexpr double year = cloudfall::constants::year;        // s (Julian year)

}  // namespace cloudfall::cooling::constants
