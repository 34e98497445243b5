// The one unit grammar of cloudfall: quantities in the run file ("70 K", "1e-26 erg/s"), units
// declared on parameters (ParamBuilder::unit), units written on snapshot datasets
// ("code_specific_energy/code_time") and conversions to code units (UnitSystem::to_code).
//
// An expression is a product of terms separated by spaces or '*'; a '/' divides by the term that
// follows it only ("erg/cm^3/s" = erg cm^-3 s^-1). A term is a unit word with an optional power:
// word^p, word**p, or word followed by digits (cm3 = cm^3); p may be negative or fractional.
// "1" is the dimensionless number (so "1/cm^3" = cm^-3).
//
// Unit words (cgs value):
//   mass         g (1), kg (1e3), Msun (1.989e33)
//   length       cm (1), m (1e2), km (1e5), au, AU (1.495978707e13), Rsun (6.957e10),
//                pc (3.0857e18), kpc (3.0857e21), Mpc (3.0857e24)
//   time         s (1), min (60), hr (3600), day (86400), yr (3.15576e7), kyr, Myr, Gyr
//   temperature  K (1)
//   energy       erg (1), J (1e7), eV (1.602176634e-12)
//   power        W (1e7 erg/s), Lsun (3.828e33 erg/s)
//   force        dyn (1), N (1e5)
//   pressure     Ba (1 dyn/cm^2), Pa (10 dyn/cm^2)
//   none         1, dimensionless
//   code units   code_mass M, code_length R, code_time tau = (R^3/GM)^1/2, code_velocity,
//                code_density, code_specific_energy, code_energy, code_pressure,
//                code_acceleration: their cgs value depends on the run's UnitSystem, so they are
//                for output (snapshot datasets) and for UnitSystem::to_code, not for parameters.
//
// Named dimensions (used in messages; any other product of words is accepted too):
//   velocity cm/s, m/s, km/s              acceleration cm/s^2
//   density g/cm^3                        number density cm^-3 (also 1/cm^3, 1/cm3)
//   column density cm^-2                  surface density g/cm^2
//   specific energy erg/g                 pressure dyn/cm^2 (= energy density erg/cm^3)
//   power erg/s, W, Lsun                  specific power erg/s/g (heating or cooling per mass)
//   volume emissivity erg/cm^3/s          cooling coefficient erg cm^3/s (Lambda in n^2 Lambda)
//   mass rate Msun/yr                     frequency 1/s
//   specific heat erg/g/K                 opacity cm^2/g
//
// docs/units.md has the same table. No third-party type appears here (stable SDK ABI).
#pragma once

#include <string>
#include <vector>

#include "cloudfall/export.hpp"
#include "cloudfall/units.hpp"

namespace cloudfall {

// Exponents of mass, length, time and temperature (cgs base units g, cm, s, K).
struct CLOUDFALL_API Dimension {
  double mass = 0, length = 0, time = 0, temperature = 0;
  bool operator==(const Dimension& o) const;
  bool operator!=(const Dimension& o) const { return !(*this == o); }
  std::string str() const;  // "g cm^2 s^-3" ("1" for dimensionless)
};

// One word of the grammar. Code-unit words have code = true and cgs = 0 (their value comes from
// a UnitSystem).
struct CLOUDFALL_API UnitWord {
  std::string word;
  Dimension dimension;
  double cgs = 1;
  bool code = false;
};

// A parsed unit expression: its dimension and the cgs value of one of it.
struct CLOUDFALL_API UnitValue {
  Dimension dimension;
  double cgs = 1;
  bool uses_code_units = false;
};

// Every unit word, in the order of the table above.
CLOUDFALL_API const std::vector<UnitWord>& unit_words();
// The words, comma-separated: "g, kg, Msun, cm, ..."
CLOUDFALL_API std::string unit_word_list();

// Parses an expression; code_* words need `code` (the run's units). Throws Error:
// "unit 'furlong/s': unknown word 'furlong' (unit words: g, kg, ...)".
CLOUDFALL_API UnitValue parse_unit(const std::string& expression, const UnitSystem* code = nullptr);

// The name of a dimension ("power", "velocity"), or its exponents ("g cm^5 s^-3") when unnamed.
CLOUDFALL_API std::string dimension_name(const Dimension& d);
// The usual spellings of the dimension of `unit` ("cm/s, m/s, km/s"), or `unit` itself.
CLOUDFALL_API std::string spellings_of(const std::string& unit);

// "", "1" and "code" declare a plain number (dimensionless, or in code units): no unit words.
CLOUDFALL_API bool is_plain_number_unit(const std::string& unit);

// Checks a parameter's declared unit: a plain-number unit or an expression of physical words.
// Throws Error naming the unit, the parameter and the accepted words otherwise.
CLOUDFALL_API void check_declared_unit(const std::string& unit, const std::string& parameter);

}  // namespace cloudfall
