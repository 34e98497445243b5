#include "cloudfall/units.hpp"

#include <cmath>

namespace cloudfall {

UnitSystem UnitSystem::from_mass_length(double mass_g, double length_cm) {
  UnitSystem u;
  u.mass_g = mass_g;
  u.length_cm = length_cm;
  u.time_s = std::sqrt(length_cm * length_cm * length_cm / (constants::G * mass_g));
  u.velocity_cm_s = std::sqrt(constants::G * mass_g / length_cm);
  u.density_g_cm3 = mass_g / (length_cm * length_cm * length_cm);
  u.specific_energy_erg_g = constants::G * mass_g / length_cm;
  u.energy_erg = u.specific_energy_erg_g * mass_g;
  u.pressure_dyn_cm2 = u.density_g_cm3 * u.specific_energy_erg_g;
  u.acceleration_cm_s2 = constants::G * mass_g / (length_cm * length_cm);
  return u;
}

}  // namespace cloudfall
