#include "commands.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cloudfall/roles.hpp"
#include "cloudfall_core/config.hpp"
#include "cloudfall_core/run_log.hpp"
#include "cloudfall_core/simulation.hpp"

namespace cloudfall::cli {

using core::PluginManager;

namespace {

const char* kUsage = R"(usage: cloudfall <command> [options]

commands:
  run CONFIG [--set section.key=value]... [--output DIR] [--plugin-path DIR]... [--quiet]
        validate CONFIG, load its plugins and run it: snapshots, stats.csv and run.log in the output folder
  check CONFIG [--set ...] [--plugin-path DIR]...
        validate CONFIG, load and create its modules, print the resolved configuration; writes nothing
  plugins [--plugin-path DIR]...
        every plugin found: name, role, version, description, library
  describe NAME [--plugin-path DIR]...
        a plugin's parameters (name, type, default, unit, allowed values, doc) and a YAML template
  tabulate NAME --AXIS VALUES... [--set NAME.key=value]... [--units-mass M] [--units-length L]
        print a plugin's table as CSV in cgs (e.g. cloudfall tabulate molecular --rho 1e-22 --T 10:1000:50);
        VALUES is a comma-separated list or lo:hi:count (logarithmic)

  --help, -h   this text (also after a command)     --version   the version
)";

struct Common {
  std::vector<std::string> positional;
  std::vector<core::Override> overrides;
  std::vector<std::string> plugin_dirs;
  std::string output;
  bool quiet = false;
  bool help = false;
  std::vector<std::pair<std::string, std::string>> extra;  // --name value (tabulate axes)
};

Common parse(const std::vector<std::string>& a, bool allow_extra) {
  Common c;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string& s = a[i];
    auto value = [&](const std::string& opt) -> std::string {
      if (i + 1 >= a.size()) throw UsageError(opt + " needs a value");
      return a[++i];
    };
    if (s == "--help" || s == "-h") c.help = true;
    else if (s == "--version") c.help = true;
    else if (s == "--set") c.overrides.push_back(core::parse_override(value(s)));
    else if (s.rfind("--set=", 0) == 0) c.overrides.push_back(core::parse_override(s.substr(6)));
    else if (s == "--output" || s == "-o") c.output = value(s);
    else if (s == "--plugin-path") c.plugin_dirs.push_back(value(s));
    else if (s == "--quiet" || s == "-q") c.quiet = true;
    else if (s.rfind("--", 0) == 0 && allow_extra) c.extra.push_back({s.substr(2), value(s)});
    else if (s.rfind("-", 0) == 0 && s.size() > 1 && !std::isdigit(static_cast<unsigned char>(s[1])))
      throw UsageError("unknown option '" + s + "' (see cloudfall --help)");
    else c.positional.push_back(s);
  }
  return c;
}

bool help_requested(const Common& c) {
  if (c.help) std::cout << kUsage;
  return c.help;
}

std::string one_config(const Common& c, const char* cmd) {
  if (c.positional.size() != 1)
    throw UsageError(std::string(cmd) + " takes one run file: cloudfall " + cmd + " CONFIG.yaml");
  return c.positional[0];
}

// Finds a plugin by name in any role.
std::pair<std::string, core::PluginInfo> find_any(PluginManager& pm, const std::string& name) {
  for (const RoleInfo& r : roles()) {
    std::error_code ec;
    bool present = false;
    for (const auto& d : pm.dirs())
      if (std::filesystem::exists(std::filesystem::path(d) / PluginManager::library_file(r.name, name), ec))
        present = true;
    if (present) return {r.name, pm.find(r.name, name)};
  }
  std::string names;
  for (const auto& p : pm.list_all()) names += (names.empty() ? "" : ", ") + p.name;
  std::string near = core::nearest_word(name, [&] {
    std::vector<std::string> v;
    for (const auto& p : pm.list_all()) v.push_back(p.name);
    return v;
  }());
  throw Error("no plugin named '" + name + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?") +
              " (found: " + names + ")");
}

std::vector<double> parse_axis(const std::string& name, const std::string& text) {
  std::vector<double> v;
  auto num = [&](const std::string& s) {
    char* end = nullptr;
    double x = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end) throw UsageError("--" + name + ": '" + s + "' is not a number");
    return x;
  };
  if (std::count(text.begin(), text.end(), ':') == 2) {
    auto a = text.find(':'), b = text.rfind(':');
    double lo = num(text.substr(0, a)), hi = num(text.substr(a + 1, b - a - 1));
    double cnt = num(text.substr(b + 1));
    if (!(lo > 0 && hi > 0) || cnt < 1 || std::floor(cnt) != cnt)
      throw UsageError("--" + name + " lo:hi:count needs lo, hi > 0 and a whole count >= 1, got '" + text + "'");
    int n = int(cnt);
    for (int k = 0; k < n; ++k) v.push_back(n == 1 ? lo : lo * std::pow(hi / lo, double(k) / (n - 1)));
  } else {
    std::stringstream ss(text);
    for (std::string s; std::getline(ss, s, ',');) v.push_back(num(s));
  }
  if (v.empty()) throw UsageError("--" + name + " needs values");
  return v;
}

}  // namespace

void print_usage(std::ostream& os) { os << kUsage; }

int cmd_run(const std::vector<std::string>& args) {
  Common c = parse(args, false);
  if (help_requested(c)) return 0;
  core::RunOptions o;
  o.config_file = one_config(c, "run");
  o.overrides = c.overrides;
  o.output_dir = c.output;
  o.plugin_dirs = c.plugin_dirs;
  o.quiet = c.quiet;
  return core::run_simulation(o);
}

int cmd_check(const std::vector<std::string>& args) {
  Common c = parse(args, false);
  if (help_requested(c)) return 0;
  core::RunOptions o;
  o.config_file = one_config(c, "check");
  o.overrides = c.overrides;
  o.output_dir = c.output;
  o.plugin_dirs = c.plugin_dirs;
  core::PreparedRun run = core::prepare_run(o);
  core::RunLog log;
  core::ModuleSet modules = core::create_modules(run, log);
  std::cout << run.config.resolved_yaml;
  State state;
  core::initialise_state(modules, state, run.units, log);
  for (const auto& w : run.plugins->warnings()) std::cerr << "warning: " << w << "\n";
  for (const auto& w : run.config.warnings) std::cerr << "warning: " << w << "\n";
  std::cerr << o.config_file << ": ok (" << run.config.modules.size() << " modules, " << state.particles.size()
            << " particles)\n";
  return 0;
}

int cmd_plugins(const std::vector<std::string>& args) {
  Common c = parse(args, false);
  if (help_requested(c)) return 0;
  PluginManager pm(PluginManager::search_path(c.plugin_dirs, {}));
  auto all = pm.list_all();
  std::cout << std::left << std::setw(22) << "name" << std::setw(20) << "role" << std::setw(9) << "version"
            << "description\n";
  for (const auto& p : all)
    std::cout << std::setw(22) << p.name << std::setw(20) << p.role << std::setw(9) << p.version
              << p.description << "\n"
              << std::setw(51) << "" << p.path << "\n";
  for (const auto& w : pm.warnings()) std::cerr << "warning: " << w << "\n";
  if (all.empty()) {
    std::cerr << "no plugins found; searched:\n";
    for (const auto& d : pm.dirs()) std::cerr << "  " << d << "\n";
    return 1;
  }
  return 0;
}

int cmd_describe(const std::vector<std::string>& args) {
  Common c = parse(args, false);
  if (help_requested(c)) return 0;
  if (c.positional.size() != 1) throw UsageError("describe takes one plugin name: cloudfall describe sph");
  PluginManager pm(PluginManager::search_path(c.plugin_dirs, {}));
  auto [role, info] = find_any(pm, c.positional[0]);
  core::describe_plugin(std::cout, info.descriptor->describe(), role);
  std::cout << "\nlibrary: " << info.path << " (version " << info.version << ", SDK " << info.sdk_version << ")\n";
  return 0;
}

int cmd_tabulate(const std::vector<std::string>& args) {
  Common c = parse(args, true);
  if (help_requested(c)) return 0;
  if (c.positional.size() != 1)
    throw UsageError("tabulate takes one plugin name: cloudfall tabulate molecular --rho 1e-22 --T 10:1000:20");
  const std::string name = c.positional[0];
  PluginManager pm(PluginManager::search_path(c.plugin_dirs, {}));
  auto [role, info] = find_any(pm, name);
  // The plugin's parameters: defaults, with --set NAME.key=value (or section.key=value) applied.
  const std::string section = role_info(role).section;
  std::string yaml = section + ":\n  plugin: " + name + "\n";
  double mass = 1.0e4, length = 12.6;
  std::vector<std::pair<std::string, std::string>> axes_given;
  for (const auto& [k, v] : c.extra) {
    if (k == "units-mass") mass = std::stod(v);
    else if (k == "units-length") length = std::stod(v);
    else axes_given.push_back({k, v});
  }
  std::vector<core::Override> ov;
  for (auto o : c.overrides) {
    auto dot = o.key.find('.');
    if (o.key.substr(0, dot) == name) o.key = section + o.key.substr(dot);
    ov.push_back(o);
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
  auto run = [&](auto handle) {
    auto axes = handle->tabulate_axes();
    if (axes.empty()) throw Error("plugin '" + name + "' has nothing to tabulate");
    std::vector<std::vector<double>> values(axes.size());
    for (const auto& [k, v] : axes_given) {
      bool found = false;
      for (std::size_t a = 0; a < axes.size(); ++a)
        if (axes[a].name == k) { values[a] = parse_axis(k, v); found = true; }
      if (!found) {
        std::string list;
        for (const auto& a : axes) list += (list.empty() ? "--" : ", --") + a.name + " (" + a.unit + ")";
        throw UsageError("tabulate " + name + ": unknown option --" + k + " (takes " + list + ")");
      }
    }
    for (std::size_t a = 0; a < axes.size(); ++a)
      if (values[a].empty())
        throw UsageError("tabulate " + name + ": give --" + axes[a].name + " (" + axes[a].doc + ", " + axes[a].unit +
                         "): a list like 1,2,3 or lo:hi:count");
    table = handle->tabulate(values);
  };
  run(pm.create_module(role, name, sel->params, ctx));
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
  return 0;
}

}  // namespace cloudfall::cli
