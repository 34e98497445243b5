// The unit grammar (unit_grammar.hpp): words, named dimensions, parsing.
#include "cloudfall/unit_grammar.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "cloudfall/errors.hpp"

namespace cloudfall {

namespace {

constexpr Dimension kNone{0, 0, 0, 0};
constexpr Dimension kMass{1, 0, 0, 0};
constexpr Dimension kLength{0, 1, 0, 0};
constexpr Dimension kTime{0, 0, 1, 0};
constexpr Dimension kTemperature{0, 0, 0, 1};
constexpr Dimension kEnergy{1, 2, -2, 0};
constexpr Dimension kPower{1, 2, -3, 0};
constexpr Dimension kForce{1, 1, -2, 0};
constexpr Dimension kPressure{1, -1, -2, 0};

struct NamedDimension {
  const char* name;
  Dimension dimension;
  const char* spellings;
};

// Names for messages; the spellings are what a message suggests.
const NamedDimension kNamed[] = {
    {"dimensionless number", kNone, "1"},
    {"mass", kMass, "g, kg, Msun"},
    {"length", kLength, "cm, m, km, au, AU, Rsun, pc, kpc, Mpc"},
    {"time", kTime, "s, min, hr, day, yr, kyr, Myr, Gyr"},
    {"temperature", kTemperature, "K"},
    {"velocity", {0, 1, -1, 0}, "cm/s, m/s, km/s"},
    {"acceleration", {0, 1, -2, 0}, "cm/s^2"},
    {"density", {1, -3, 0, 0}, "g/cm^3"},
    {"number density", {0, -3, 0, 0}, "cm^-3, 1/cm^3"},
    {"column density", {0, -2, 0, 0}, "cm^-2"},
    {"surface density", {1, -2, 0, 0}, "g/cm^2"},
    {"energy", kEnergy, "erg, J, eV"},
    {"specific energy", {0, 2, -2, 0}, "erg/g"},
    {"pressure", kPressure, "dyn/cm^2, erg/cm^3, Ba, Pa"},
    {"force", kForce, "dyn, N"},
    {"power", kPower, "erg/s, W, Lsun"},
    {"specific power", {0, 2, -3, 0}, "erg/s/g"},
    {"volume emissivity", {1, -1, -3, 0}, "erg/cm^3/s"},
    {"cooling coefficient", {1, 5, -3, 0}, "erg cm^3/s"},
    {"mass rate", {1, 0, -1, 0}, "g/s, Msun/yr"},
    {"frequency", {0, 0, -1, 0}, "1/s"},
    {"specific heat", {0, 2, -2, -1}, "erg/g/K"},
    {"opacity", {-1, 2, 0, 0}, "cm^2/g"},
};

std::vector<UnitWord> make_words() {
  using namespace constants;
  auto w = [](const char* word, Dimension d, double cgs) { return UnitWord{word, d, cgs, false}; };
  auto code = [](const char* word, Dimension d) { return UnitWord{word, d, 0.0, true}; };
  return {
      w("g", kMass, 1.0), w("kg", kMass, 1e3), w("Msun", kMass, M_sun),
      w("cm", kLength, 1.0), w("m", kLength, 1e2), w("km", kLength, km), w("au", kLength, au),
      w("AU", kLength, au), w("Rsun", kLength, 6.957e10), w("pc", kLength, parsec),
      w("kpc", kLength, 1e3 * parsec), w("Mpc", kLength, 1e6 * parsec),
      w("s", kTime, 1.0), w("min", kTime, 60.0), w("hr", kTime, 3600.0), w("day", kTime, 86400.0),
      w("yr", kTime, year), w("kyr", kTime, 1e3 * year), w("Myr", kTime, 1e6 * year),
      w("Gyr", kTime, 1e9 * year),
      w("K", kTemperature, 1.0),
      w("erg", kEnergy, 1.0), w("J", kEnergy, 1e7), w("eV", kEnergy, eV),
      w("W", kPower, 1e7), w("Lsun", kPower, L_sun),
      w("dyn", kForce, 1.0), w("N", kForce, 1e5),
      w("Ba", kPressure, 1.0), w("Pa", kPressure, 10.0),
      w("1", kNone, 1.0), w("dimensionless", kNone, 1.0),
      code("code_mass", kMass), code("code_length", kLength), code("code_time", kTime),
      code("code_velocity", {0, 1, -1, 0}), code("code_density", {1, -3, 0, 0}),
      code("code_specific_energy", {0, 2, -2, 0}), code("code_energy", kEnergy),
      code("code_pressure", kPressure), code("code_acceleration", {0, 1, -2, 0}),
  };
}

// The UnitSystem member holding each code word's cgs value.
struct CodeWord {
  const char* word;
  double UnitSystem::*member;
};
const CodeWord kCodeWords[] = {
    {"code_mass", &UnitSystem::mass_g},
    {"code_length", &UnitSystem::length_cm},
    {"code_time", &UnitSystem::time_s},
    {"code_velocity", &UnitSystem::velocity_cm_s},
    {"code_density", &UnitSystem::density_g_cm3},
    {"code_specific_energy", &UnitSystem::specific_energy_erg_g},
    {"code_energy", &UnitSystem::energy_erg},
    {"code_pressure", &UnitSystem::pressure_dyn_cm2},
    {"code_acceleration", &UnitSystem::acceleration_cm_s2},
};

double code_value(const UnitSystem& u, const std::string& word) {
  for (const auto& c : kCodeWords)
    if (word == c.word) return u.*(c.member);
  return 0.0;
}

const UnitWord* find_word(const std::string& word) {
  for (const auto& w : unit_words())
    if (w.word == word) return &w;
  return nullptr;
}

std::string format_power(double p) {
  std::ostringstream os;
  os << p;
  return os.str();
}

Dimension scaled(const Dimension& d, double p) {
  return {d.mass * p, d.length * p, d.time * p, d.temperature * p};
}

Dimension sum(const Dimension& a, const Dimension& b) {
  return {a.mass + b.mass, a.length + b.length, a.time + b.time, a.temperature + b.temperature};
}

// One term, "word", "word^p", "word**p" or "word3": the word and its power.
const UnitWord* parse_term(const std::string& term, double* power, std::string* why) {
  std::size_t caret = term.find('^'), skip = 1;
  if (caret == std::string::npos) {
    caret = term.find("**");
    skip = 2;
  }
  std::string word = term, p;
  if (caret != std::string::npos) {
    word = term.substr(0, caret);
    p = term.substr(caret + skip);
  } else if (!find_word(term)) {  // trailing digits: cm3 = cm^3
    std::size_t k = term.size();
    while (k > 0 && std::isdigit(static_cast<unsigned char>(term[k - 1]))) --k;
    if (k > 0 && k < term.size()) {
      word = term.substr(0, k);
      p = term.substr(k);
    }
  }
  *power = 1.0;
  if (!p.empty() || caret != std::string::npos) {
    char* end = nullptr;
    *power = std::strtod(p.c_str(), &end);
    if (p.empty() || end != p.c_str() + p.size() || !std::isfinite(*power)) {
      *why = "bad power '" + p + "'";
      return nullptr;
    }
  }
  const UnitWord* w = find_word(word);
  if (!w) *why = "unknown word '" + word + "'";
  return w;
}

}  // namespace

bool Dimension::operator==(const Dimension& o) const {
  auto eq = [](double a, double b) { return std::fabs(a - b) < 1e-9; };
  return eq(mass, o.mass) && eq(length, o.length) && eq(time, o.time) && eq(temperature, o.temperature);
}

std::string Dimension::str() const {
  std::string s;
  auto add = [&](const char* base, double p) {
    if (std::fabs(p) < 1e-9) return;
    s += (s.empty() ? "" : " ") + std::string(base) + (std::fabs(p - 1) < 1e-9 ? "" : "^" + format_power(p));
  };
  add("g", mass);
  add("cm", length);
  add("s", time);
  add("K", temperature);
  return s.empty() ? "1" : s;
}

const std::vector<UnitWord>& unit_words() {
  static const std::vector<UnitWord> words = make_words();
  return words;
}

std::string unit_word_list() {
  std::string s;
  for (const auto& w : unit_words()) s += (s.empty() ? "" : ", ") + w.word;
  return s;
}

namespace {

// Parses `unit`; on failure returns false with the reason in *why.
bool try_parse(const std::string& unit, const UnitSystem* code, UnitValue* out, std::string* why) {
  UnitValue v;
  bool divide = false, any = false;
  std::size_t i = 0;
  while (i < unit.size()) {
    const char c = unit[i];
    if (c == ' ' || c == '\t') { ++i; continue; }
    if (c == '/') {
      if (divide || !any) { *why = "a '/' needs a unit on each side"; return false; }
      divide = true;
      ++i;
      continue;
    }
    if (c == '*' && !(i + 1 < unit.size() && unit[i + 1] == '*')) { ++i; continue; }
    std::size_t j = i;
    while (j < unit.size() && unit[j] != ' ' && unit[j] != '\t' && unit[j] != '/') {
      if (unit[j] == '*') {
        if (j + 1 < unit.size() && unit[j + 1] == '*') { j += 2; continue; }  // "**" is a power
        break;
      }
      ++j;
    }
    double power = 1.0;
    const UnitWord* w = parse_term(unit.substr(i, j - i), &power, why);
    i = j;
    if (!w) return false;
    if (divide) power = -power;
    divide = false;
    any = true;
    double value = w->cgs;
    if (w->code) {
      if (!code) { *why = "'" + w->word + "' is a code unit, whose value depends on the run's units"; return false; }
      value = code_value(*code, w->word);
      v.uses_code_units = true;
    }
    v.cgs *= std::pow(value, power);
    v.dimension = sum(v.dimension, scaled(w->dimension, power));
  }
  if (divide) { *why = "a '/' needs a unit on each side"; return false; }
  *out = v;
  return true;
}

}  // namespace

UnitValue parse_unit(const std::string& unit, const UnitSystem* code) {
  UnitValue v;
  std::string why;
  if (!try_parse(unit, code, &v, &why))
    throw Error("unit '" + unit + "': " + why + " (unit words: " + unit_word_list() + "; see docs/units.md)");
  return v;
}

std::string dimension_name(const Dimension& d) {
  for (const auto& n : kNamed)
    if (n.dimension == d) return n.name;
  return d.str();
}

std::string spellings_of(const std::string& unit) {
  try {
    const Dimension d = parse_unit(unit).dimension;
    for (const auto& n : kNamed)
      if (n.dimension == d) return n.spellings;
  } catch (const Error&) {
  }
  return unit;
}

bool is_plain_number_unit(const std::string& unit) { return unit.empty() || unit == "1" || unit == "code"; }

void check_declared_unit(const std::string& unit, const std::string& parameter) {
  if (is_plain_number_unit(unit)) return;
  UnitValue v;
  std::string why;
  if (!try_parse(unit, nullptr, &v, &why))
    throw Error("parameter '" + parameter + "': unit '" + unit + "' is not a unit: " + why +
                " (accepted: 'code' for a number in code units, '1' for a dimensionless one, or a product of the "
                "unit words " + unit_word_list() + " other than code_*; see docs/units.md)");
}

double UnitSystem::code_unit_cgs(const Dimension& d) const {
  return std::pow(mass_g, d.mass) * std::pow(length_cm, d.length) * std::pow(time_s, d.time);
}

double UnitSystem::to_code(double value, const std::string& unit) const {
  const UnitValue v = parse_unit(unit, this);
  return value * v.cgs / code_unit_cgs(v.dimension);
}

double UnitSystem::from_code(double value, const std::string& unit) const {
  const UnitValue v = parse_unit(unit, this);
  return value * code_unit_cgs(v.dimension) / v.cgs;
}

}  // namespace cloudfall
