// The core's implementation of the integrator's Driver: the evaluation stages in the order of the
// role registry, each call wrapped so that a plugin's exception names the plugin and the stage,
// and each followed by the finite check of every particle field (finite_check.hpp), which throws
// NonFiniteError naming the plugin, the stage, the field and the particles.
#pragma once

#include <array>
#include <new>

#include "cloudfall_core/simulation.hpp"
#include "finite_check.hpp"

namespace cloudfall::core {

class CoreDriver final : public Driver {
 public:
  explicit CoreDriver(ModuleSet& modules);
  void evaluate(State& s) override;
  void energy_update(State& s, const double* u_start, double dt) override;
  void energy_update(State& s, const double* u_start, const double* dt) override;
  void after_drift(State& s) override;
  bool evolves_energy() const override;

  // The modules of one generic stage, in role order: what run_stage calls.
  void run_stage(Stage st, State& s);
  // The initial state: density, u from T by the EOS, then a full evaluation.
  void initialise(State& s);
  // Smallest step the modules allow now.
  double dt_limit(const State& s, std::string* limiter) const;

  // Whether every module's stage call (and the core's energy update) is followed by the finite
  // check; on by default. Off, the run loop's own check after each step is the only one.
  void set_check_every_stage(bool on) { check_every_stage_ = on; }
  bool check_every_stage() const { return check_every_stage_; }

 private:
  static constexpr std::size_t kStages = static_cast<std::size_t>(Stage::Analyse) + 1;
  void run_stage(Stage st, State& s, FiniteScope scope);
  void evaluate_active(State& s);
  void check(const State& s, const std::string& plugin, const char* stage, FiniteScope scope = FiniteScope::all) const;
  bool check_every_stage_ = true;
  ModuleSet& m_;
  std::array<std::vector<std::pair<std::string, Module*>>, kStages> schedule_;
  Eos* eos_ = nullptr;
  Cooling* cooling_ = nullptr;
  double source_power_ = 0;  // sum m du/dt added by the Sources stage of the last evaluation
};

// Individual time steps: each gas particle's du/dt from the Sources stage at its last evaluation
// and at the one before (the start of its step), for the energy the sources add over its step.
// Gas fields the core declares (not in snapshots, in checkpoints) when run.timesteps is individual.
inline constexpr const char* kSourceRateField = "SourceRate";
inline constexpr const char* kSourceRateStartField = "SourceRateStart";

// Runs f(); an exception from it becomes an Error naming the plugin and stage. A ConfigError, and
// a NonFiniteError (which already names the stage that made the value, e.g. inside the
// integrator's step), pass unchanged.
template <class F>
void stage(const std::string& plugin, const char* stage_name, const State& s, F&& f) {
  try {
    f();
  } catch (const ConfigError&) {
    throw;
  } catch (const NonFiniteError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw Error("plugin '" + plugin + "' ran out of memory in stage '" + stage_name + "' at step " +
                std::to_string(s.step()) + " (std::bad_alloc): the run needs more memory than is available; use "
                "fewer particles (or coarser grids), or a machine with more memory");
  } catch (const std::exception& e) {
    throw Error("plugin '" + plugin + "' failed in stage '" + stage_name + "' at step " + std::to_string(s.step()) +
                " (t = " + std::to_string(s.time()) + "): " + e.what());
  }
}

}  // namespace cloudfall::core
