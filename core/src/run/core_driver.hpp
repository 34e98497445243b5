// The core's implementation of the integrator's Driver: the derivative stages in their fixed order,
// each wrapped so that a plugin's exception names the plugin and the stage.
#pragma once

#include "cloudfall_core/simulation.hpp"

namespace cloudfall::core {

class CoreDriver final : public Driver {
 public:
  explicit CoreDriver(ModuleSet& modules) : m_(modules) {}
  void evaluate(State& s) override;
  void energy_update(State& s, double dt) override;
  void after_drift(State& s) override;
  bool evolves_energy() const override;

  // The initial state: density, u from T by the EOS, then a full evaluation.
  void initialise(State& s);
  // Smallest step the modules allow now.
  double dt_limit(const State& s, std::string* limiter) const;

 private:
  ModuleSet& m_;
};

// Runs f(); an exception from it becomes an Error naming the plugin and stage.
template <class F>
void stage(const std::string& plugin, const char* stage_name, const State& s, F&& f) {
  try {
    f();
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw Error("plugin '" + plugin + "' failed in stage '" + stage_name + "' at step " + std::to_string(s.step) +
                " (t = " + std::to_string(s.time) + "): " + e.what());
  }
}

}  // namespace cloudfall::core
