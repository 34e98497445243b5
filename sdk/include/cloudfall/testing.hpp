// Test helpers for plugin authors: build a module's Params as the core would for a YAML section,
// every default filled in and the given values marked as given (without the core's validation).
#pragma once

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cloudfall/params.hpp"
#include "cloudfall/roles/initial_conditions.hpp"

namespace cloudfall::testing {

inline Params resolve_params(const ParamSpec& spec,
                             std::initializer_list<std::pair<std::string, ParamValue>> given = {}) {
  Params p(spec.name);
  for (const ParamDef& d : spec.params())
    if (d.default_value) p.set(d.name, *d.default_value, SourceLocation{}, false);
  for (const auto& [key, value] : given) {
    if (!spec.find(key)) throw std::logic_error("test sets unknown key " + key);
    p.set(key, value, SourceLocation{}, true);
  }
  p.bind(spec);
  for (const auto& [key, message] : spec.broken_rules(p)) p.error(key, message);  // as the core would
  return p;
}

// The code units of ML91's standard cloud: M = 1e4 Msun, R = 12.6 pc (docs/physics/stability.md §6).
inline UnitSystem cloud_units() { return UnitSystem::from_mass_length(1e4 * constants::M_sun, 12.6 * constants::parsec); }

// A RunContext in those units, for constructing a module in a test.
inline RunContext cloud_context() {
  RunContext c;
  c.units = cloud_units();
  return c;
}

// The particles an initial-conditions module makes with these parameters, in the standard cloud's units.
template <class IC>
Particles generate_ic(std::initializer_list<std::pair<std::string, ParamValue>> given = {}) {
  State state;
  state.units = cloud_units();
  IC ic(resolve_params(IC::describe(), given), RunContext{});
  ParticleBuilder b(state.particles);
  ic.generate(b, state);
  return std::move(state.particles);
}

// The columns of a run's stats.csv by name (the header's names); throws if the file cannot be read.
inline std::map<std::string, std::vector<double>> read_stats_csv(const std::string& file) {
  std::ifstream f(file);
  if (!f) throw std::runtime_error("cannot read " + file);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::size_t k = 0;
    for (std::string c; std::getline(ls, c, ',') && k < names.size(); ++k) cols[names[k]].push_back(std::stod(c));
  }
  return cols;
}

// Kolmogorov-Smirnov distance of a sample from the distribution function cdf.
template <class F>
double ks_distance(std::vector<double> v, F cdf) {
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  double d = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double f = cdf(v[i]);
    d = std::max({d, std::abs(f - i / n), std::abs(f - (i + 1) / n)});
  }
  return d;
}

// P(sqrt(N) D > 1.95) = 0.1% for a sample of the distribution: a correct sampler fails it once in a
// thousand seeds (with fixed seeds the test is deterministic).
inline double ks_bound(std::size_t n) { return 1.95 / std::sqrt(static_cast<double>(n)); }

}  // namespace cloudfall::testing
