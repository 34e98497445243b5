// cloudfall tabulate NAME --AXIS VALUES...: a plugin's table as CSV, in cgs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>

#include "cloudfall/role.hpp"
#include "cloudfall/roles.hpp"
#include "cloudfall/units.hpp"
#include "cloudfall_core/config.hpp"
#include "cloudfall_core/run_log.hpp"
#include "command_support.hpp"
#include "commands.hpp"

namespace cloudfall::cli {

namespace {

double axis_number(const std::string& axis, const std::string& s) {
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (s.empty() || end == s.c_str() || *end) throw UsageError("--" + axis + ": '" + s + "' is not a number");
  if (!std::isfinite(x)) throw UsageError("--" + axis + ": '" + s + "' is not a finite number");
  if (!(x > 0)) throw UsageError("--" + axis + ": " + s + " is not positive (every axis is a density or a temperature)");
  return x;
}

// "1,2,3" or "lo:hi:count" (count values spaced logarithmically from lo to hi).
std::vector<double> parse_axis(const std::string& name, const std::string& text) {
  std::vector<double> v;
  if (std::count(text.begin(), text.end(), ':') == 2) {
    auto a = text.find(':'), b = text.rfind(':');
    const double lo = axis_number(name, text.substr(0, a)), hi = axis_number(name, text.substr(a + 1, b - a - 1));
    const double cnt = axis_number(name, text.substr(b + 1));
    if (!(lo > 0 && hi > 0) || cnt < 1 || std::floor(cnt) != cnt || cnt > 1e6)
      throw UsageError("--" + name + " lo:hi:count needs lo, hi > 0 and a whole count in [1, 1e6], got '" + text +
                       "'");
    const int n = int(cnt);
    for (int k = 0; k < n; ++k) v.push_back(n == 1 ? lo : lo * std::pow(hi / lo, double(k) / (n - 1)));
  } else {
    std::stringstream ss(text);
    for (std::string s; std::getline(ss, s, ',');) v.push_back(axis_number(name, s));
  }
  if (v.empty()) throw UsageError("--" + name + " needs values");
  return v;
}

// --units-mass / --units-length: a number in Msun (pc), or a quantity with a unit word.
double unit_option(const std::string& option, const std::string& text, const char* unit) {
  double value = 0;
  std::string error;
  if (!core::parse_quantity(text, unit, &value, &error))
    throw UsageError(option + ": " + error);
  if (!(value > 0) || !std::isfinite(value))
    throw UsageError(option + ": " + text + " is not a positive finite " + (std::string(unit) == "pc" ? "length" : "mass"));
  return value;
}

// The values of every axis the module tabulates over, in its order, from the --AXIS options.
std::vector<std::vector<double>> axis_values(const std::string& name, const std::vector<TableAxis>& axes,
                                             const std::vector<std::pair<std::string, std::string>>& given) {
  if (axes.empty()) throw Error("plugin '" + name + "' has nothing to tabulate");
  std::vector<std::vector<double>> values(axes.size());
  for (const auto& [k, v] : given) {
    auto it = std::find_if(axes.begin(), axes.end(), [&](const TableAxis& a) { return a.name == k; });
    if (it == axes.end()) {
      std::string list;
      for (const auto& a : axes) list += (list.empty() ? "--" : ", --") + a.name + " (" + a.unit + ")";
      throw UsageError("tabulate " + name + ": unknown option --" + k + " (takes " + list + ")");
    }
    values[std::size_t(it - axes.begin())] = parse_axis(k, v);
  }
  for (std::size_t a = 0; a < axes.size(); ++a)
    if (values[a].empty())
      throw UsageError("tabulate " + name + ": give --" + axes[a].name + " (" + axes[a].doc + ", " + axes[a].unit +
                       "): a list like 1,2,3 or lo:hi:count");
  return values;
}

void print_csv(const Table& table) {
  for (std::size_t k = 0; k < table.columns.size(); ++k) std::cout << (k ? "," : "") << table.columns[k];
  std::cout << "\n";
  for (const auto& row : table.rows) {
    for (std::size_t k = 0; k < row.size(); ++k) {
      char b[32];
      std::snprintf(b, sizeof b, "%.6e", row[k]);
      std::cout << (k ? "," : "") << b;
    }
    std::cout << "\n";
  }
}

}  // namespace

int cmd_tabulate(const Options& o) {
  if (o.positional.size() != 1)
    throw UsageError("tabulate takes one plugin name: cloudfall tabulate molecular --rho 1e-22 --T 10:1000:20");
  const std::string name = o.positional[0];
  const double mass = unit_option("--units-mass", o.units_mass, "Msun");
  const double length = unit_option("--units-length", o.units_length, "pc");
  core::PluginManager pm(core::PluginManager::search_path(o.plugin_dirs, {}));
  auto [role, info] = find_any_role(pm, name);
  // The plugin's parameters: defaults, with --set NAME.key=value (or section.key=value) applied.
  const std::string section = role_info(role).section;
  const std::string yaml = section + ":\n  plugin: " + name + "\n";
  std::vector<core::Override> ov = parse_overrides(o.sets);
  for (auto& x : ov) {
    auto dot = x.key.find('.');
    if (x.key.substr(0, dot) == name) x.key = section + x.key.substr(dot);
  }
  core::ConfigDocument doc = core::ConfigDocument::from_string(yaml, "tabulate", ov);
  core::RunConfig cfg = doc.resolve([&](const std::string& r, const std::string& n, const SourceLocation& w) {
    return pm.describe(r, n, w);
  });
  core::RunLog log;
  RunContext ctx;
  ctx.units = UnitSystem::from_mass_length(mass * constants::M_sun, length * constants::parsec);
  ctx.log = &log;
  const core::ModuleSelection* sel = cfg.find(role);
  Table table;
  auto module = pm.create_module(role, name, sel->params, ctx);
  table = module->tabulate(axis_values(name, module->tabulate_axes(), o.axes));
  print_csv(table);
  return 0;
}

}  // namespace cloudfall::cli
