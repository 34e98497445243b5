// A run: the configuration resolved, the modules loaded, the time-step loop (issue 2 "Scheduler").
#pragma once

#include "cloudfall/export.hpp"

#include <memory>
#include <string>
#include <vector>

#include "cloudfall/roles.hpp"
#include "cloudfall_core/config.hpp"
#include "cloudfall_core/plugin_manager.hpp"

namespace cloudfall::core {

struct CLOUDFALL_API RunOptions {
  std::string config_file;
  std::vector<Override> overrides;          // --set
  std::string output_dir;                   // --output (empty: output.dir)
  std::vector<std::string> plugin_dirs;     // --plugin-path
  bool quiet = false;                       // --quiet: no progress lines
};

// One module of a run and the role it plays.
struct CLOUDFALL_API LoadedModule {
  std::string role;  // the role's name (role.hpp)
  ModuleHandle<Module> handle;
  const std::string& name() const { return handle.name(); }
  Module* get() const { return handle.get(); }
};

// The modules of one run, in role order (roles()), list order within a role. Declared after the
// PluginManager that made them.
struct CLOUDFALL_API ModuleSet {
  std::vector<LoadedModule> modules;

  // The first module implementing role class R (null if none), and every one.
  template <class R>
  R* first() const {
    for (const auto& m : modules)
      if (m.role == R::role) return dynamic_cast<R*>(m.get());
    return nullptr;
  }
  template <class R>
  std::vector<std::pair<std::string, R*>> all_of() const {
    std::vector<std::pair<std::string, R*>> v;
    for (const auto& m : modules)
      if (m.role == R::role) v.emplace_back(m.name(), dynamic_cast<R*>(m.get()));
    return v;
  }
  std::vector<std::pair<std::string, Module*>> all() const;  // (name, module) for the generic hooks
  const LoadedModule* find(const Module* m) const;
};

// Loads the document, finds the plugins and validates everything; throws ConfigError listing every
// problem. Nothing is written.
struct CLOUDFALL_API PreparedRun {
  std::unique_ptr<PluginManager> plugins;
  RunConfig config;
  UnitSystem units;
};
CLOUDFALL_API PreparedRun prepare_run(const RunOptions& options);
// What prepare_run adds to a resolved configuration: the default integrator when none is named,
// the check that there are initial conditions, the unit system.
CLOUDFALL_API void complete_run(PreparedRun& run, const std::string& config_file);

// Creates the modules of a prepared run (the `check` command stops here).
CLOUDFALL_API ModuleSet create_modules(PreparedRun& run, Log& log);

// Makes the particles (declare_fields, the initial conditions, setup) and evaluates the initial
// state (density, u from T, derivatives); then every module's initial_report. Writes nothing.
// individual: run.timesteps is individual (the core's time-step fields are declared, and the first
// evaluation books the heating sources per particle).
CLOUDFALL_API void initialise_state(ModuleSet& modules, State& state, const UnitSystem& units, Log& log,
                                    bool individual = false);

// The whole run; returns the process exit code: 0 done, 4 stopped at run.max_steps before
// run.end_time, 128 + N stopped by signal N (SIGTERM, SIGINT, SIGUSR1) after writing a
// checkpoint. Errors are thrown (cloudfall::Error, ConfigError) after being written to run.log.
CLOUDFALL_API int run_simulation(const RunOptions& options);

// `cloudfall resume DIR`: continues the run whose output folder is `dir` from its newest readable
// checkpoint (options.overrides may change run.* and output.* keys only; config_file and
// output_dir are not used). Returns as run_simulation does.
CLOUDFALL_API int resume_simulation(const std::string& dir, const RunOptions& options);

}  // namespace cloudfall::core
