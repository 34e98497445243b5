// Physical constants (cgs) and the code unit system G = M = R = 1 (ML91 sec. 9; docs/physics/initial_conditions.md §1).
// Every plugin takes its constants from here: no bare 6.674e-8 elsewhere.
#pragma once

#include <cmath>

#include "cloudfall/export.hpp"

namespace cloudfall {

namespace constants {
inline constexpr double G = 6.674e-8;             // cm^3 g^-1 s^-2
inline constexpr double M_sun = 1.989e33;         // g (ML91's eq. 9.1 used 2.0e33 g)
inline constexpr double parsec = 3.0857e18;       // cm
inline constexpr double au = 1.495978707e13;      // cm
inline constexpr double k_B = 1.380649e-16;       // erg/K
inline constexpr double m_H = 1.6735575e-24;      // g, mass of an H atom
inline constexpr double year = 3.15576e7;         // s (Julian year)
inline constexpr double km = 1.0e5;               // cm
inline constexpr double eV = 1.602176634e-12;     // erg
inline constexpr double pi = 3.14159265358979323846;
inline constexpr double R0 = k_B / m_H;           // ML91's gas constant, erg g^-1 K^-1
}  // namespace constants

// Conversion factors from code units to cgs, derived from G, the mass unit M and the length unit R.
struct CLOUDFALL_API UnitSystem {
  double mass_g = constants::M_sun;        // M
  double length_cm = constants::parsec;    // R
  double time_s = 0;                       // tau = (R^3 / G M)^(1/2)
  double velocity_cm_s = 0;                // (G M / R)^(1/2)
  double density_g_cm3 = 0;                // M / R^3
  double specific_energy_erg_g = 0;        // G M / R
  double energy_erg = 0;                   // G M^2 / R
  double pressure_dyn_cm2 = 0;             // density * specific energy
  double acceleration_cm_s2 = 0;           // G M / R^2

  static UnitSystem from_mass_length(double mass_g, double length_cm);
  // Code pressure per unit code density per kelvin for mean molecular weight mu: zeta(T=1, mu) of eq. 9.2.
  double zeta_per_kelvin(double mu) const { return constants::R0 / mu / specific_energy_erg_g; }
};

}  // namespace cloudfall
