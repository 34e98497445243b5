// Constants of the molecular EOS (cgs). The physical ones come from the SDK's units.hpp;
// the H2 model constants are ML91 sec. 3's (docs/physics/molecular_eos.md §1).
#pragma once

#include <cloudfall/units.hpp>

namespace cloudfall::molecular::constants {

inline constexpr double k_boltzmann = cloudfall::constants::k_B;  // erg/K
inline constexpr double m_hydrogen = cloudfall::constants::m_H;   // g, mass of an H atom (ML91 sec. 3)
inline constexpr double gas_constant = cloudfall::constants::R0;  // R0 = k/m_H, erg/(g K)
inline constexpr double dissociation_energy = 4.477 * cloudfall::constants::eV;  // D0 of H2, erg
inline constexpr double theta_rot = 85.4;    // K, H2 rotational temperature (ML91 sec. 3)
inline constexpr double theta_vib = 6100.0;  // K, H2 vibrational temperature (ML91 sec. 3)

// eq. 3.4: y^2/(1-y) = (saha_density/(rho X)) exp(-saha_temperature/T), rho in g/cm^3
inline constexpr double saha_density = 2.11;         // g/cm^3
inline constexpr double saha_temperature = 52490.0;  // K

}  // namespace cloudfall::molecular::constants
