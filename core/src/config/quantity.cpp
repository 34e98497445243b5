// Quantities with unit words in the run file ("70 K", "12.6 pc", "2.2 km/s").
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>

#include "cloudfall/units.hpp"
#include "cloudfall_core/config.hpp"

namespace cloudfall::core {

namespace {

struct UnitWord {
  const char* dimension;
  double cgs;
};

const std::map<std::string, UnitWord>& unit_table() {
  using namespace constants;
  static const std::map<std::string, UnitWord> t = {
      {"g", {"mass", 1.0}},           {"kg", {"mass", 1e3}},           {"Msun", {"mass", M_sun}},
      {"cm", {"length", 1.0}},        {"m", {"length", 1e2}},          {"km", {"length", 1e5}},
      {"au", {"length", au}},         {"AU", {"length", au}},          {"pc", {"length", parsec}},
      {"kpc", {"length", 1e3 * parsec}},
      {"cm/s", {"velocity", 1.0}},    {"m/s", {"velocity", 1e2}},      {"km/s", {"velocity", km}},
      {"K", {"temperature", 1.0}},
      {"s", {"time", 1.0}},           {"yr", {"time", year}},          {"kyr", {"time", 1e3 * year}},
      {"Myr", {"time", 1e6 * year}},
      {"g/cm^3", {"density", 1.0}},   {"g/cm3", {"density", 1.0}},
      {"cm^-3", {"number density", 1.0}}, {"1/cm^3", {"number density", 1.0}},
      {"erg", {"energy", 1.0}},       {"erg/g", {"specific energy", 1.0}},
      {"erg/cm^3/s", {"volume emissivity", 1.0}},
  };
  return t;
}

std::string trim(const std::string& s) {
  std::size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

std::string accepted_units(const std::string& dimension) {
  std::string s;
  for (const auto& [name, w] : unit_table())
    if (dimension == w.dimension) s += (s.empty() ? "" : ", ") + name;
  return s;
}

}  // namespace

bool parse_quantity(const std::string& text, const std::string& canonical_unit, double* value,
                    std::string* error) {
  const std::string t = trim(text);
  const char* begin = t.c_str();
  char* end = nullptr;
  double x = std::strtod(begin, &end);
  if (end == begin) {
    if (t == ".inf" || t == "inf") { *value = HUGE_VAL; return true; }
    *error = "expected a number" + (canonical_unit.empty() || canonical_unit == "1" || canonical_unit == "code"
                                        ? std::string()
                                        : " (optionally with a unit, e.g. '1.0 " + canonical_unit + "')") +
             ", got '" + t + "'";
    return false;
  }
  const std::string word = trim(std::string(end));
  if (word.empty()) { *value = x; return true; }
  const auto& table = unit_table();
  auto given = table.find(word);
  auto canon = table.find(canonical_unit);
  if (canon == table.end()) {
    *error = "takes a plain number" +
             (canonical_unit.empty() || canonical_unit == "1" ? std::string() : " in " + canonical_unit) +
             ", not a quantity with the unit '" + word + "'";
    return false;
  }
  if (given == table.end()) {
    *error = "unknown unit '" + word + "' (accepted for a " + canon->second.dimension + ": " +
             accepted_units(canon->second.dimension) + ")";
    return false;
  }
  if (std::string(given->second.dimension) != canon->second.dimension) {
    *error = "'" + t + "' is a " + given->second.dimension + ", expected a " + canon->second.dimension +
             " (" + accepted_units(canon->second.dimension) + ")";
    return false;
  }
  *value = x * given->second.cgs / canon->second.cgs;
  return true;
}

std::string nearest_word(const std::string& word, const std::vector<std::string>& candidates) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        std::size_t sub = prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
      }
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  std::size_t best_d = ~std::size_t(0);
  for (const auto& c : candidates) {
    std::size_t d = distance(word, c);
    if (d < best_d) { best_d = d; best = c; }
  }
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  if (best_d <= limit) return best;
  for (const auto& c : candidates)  // a prefix ("temp" for "temperature") also counts
    if (word.size() >= 3 && c.rfind(word, 0) == 0) return c;
  return "";
}

}  // namespace cloudfall::core
