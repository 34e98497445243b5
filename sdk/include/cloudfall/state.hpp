// What a module sees of the run: the particles, the units, the time, shared services.
#pragma once

#include <string>
#include <vector>

#include "cloudfall/active_set.hpp"
#include "cloudfall/export.hpp"
#include "cloudfall/log.hpp"
#include "cloudfall/particles.hpp"
#include "cloudfall/units.hpp"

namespace cloudfall {

class Eos;
class Cooling;

// Given to every module when it is created: what it may need before any particle exists.
struct CLOUDFALL_API RunContext {
  UnitSystem units;
  Log* log = nullptr;
  int threads = 1;             // OpenMP threads in use
  unsigned long long seed = 1; // run.seed
  std::string config_dir;      // folder of the YAML file (for relative paths)
};

// What declare_metric returns: the metric's column. Set it with State::set_metric(handle, value).
struct CLOUDFALL_API MetricHandle {
  int index = -1;
  bool valid() const { return index >= 0; }
};

namespace core {
class StateControl;  // the core's write access to the bookkeeping below
}

class CLOUDFALL_API State {
 public:
  State();
  ~State();
  State(const State&) = default;
  State& operator=(const State&) = default;

  Particles particles;
  UnitSystem units;
  Log* log = nullptr;

  // The core's bookkeeping, read-only to modules.
  double time() const { return time_; }  // code units; during a step, its start (the core adds dt after)
  double dt() const { return dt_; }      // the step being taken
  long long step() const { return step_; }  // steps completed
  // Net energy removed by cooling (minus heating) so far, to the end of the last step, and the
  // part of it from the last step (code units).
  double e_rad() const { return e_rad_; }
  double e_rad_last_step() const { return e_rad_last_step_; }
  const std::string& output_dir() const { return output_dir_; }  // the run's folder ("" outside a run)
  // Individual time steps: the particles the current evaluation (or integrator call) is for
  // (active_set.hpp). With global steps every particle is active (active().all()).
  const ActiveSet& active() const { return active_; }

  // The run's equation of state (null when none): cooling asks it for u(T, rho) and the composition.
  const Eos* eos = nullptr;
  // The run's cooling module (null when none), for diagnostics that need a cooling time.
  const Cooling* cooling = nullptr;

  // Per-step numbers a module reports ("gravity.cycles", "cooling.evals_mean", ...). Declare a
  // metric once in setup() and keep the handle; its latest value is written as an extra
  // stats.csv column. Declaring the same name twice returns the same handle.
  MetricHandle declare_metric(const std::string& name, const std::string& doc);
  void set_metric(MetricHandle m, double value) {
    if (m.index < 0 || static_cast<std::size_t>(m.index) >= metric_values_.size()) bad_metric(m);
    metric_values_[static_cast<std::size_t>(m.index)] = value;
  }
  const std::vector<std::string>& metric_names() const { return metric_names_; }
  double metric(MetricHandle m) const;
  double metric(const std::string& name) const;  // 0 if not declared
  const std::string& metric_doc(const std::string& name) const;

 private:
  friend class core::StateControl;
  [[noreturn]] static void bad_metric(MetricHandle m);
  double time_ = 0;
  double dt_ = 0;
  long long step_ = 0;
  double e_rad_ = 0;
  double e_rad_last_step_ = 0;
  std::string output_dir_;
  ActiveSet active_;
  std::vector<std::string> metric_names_;
  std::vector<double> metric_values_;
  std::vector<std::string> metric_docs_;
};

}  // namespace cloudfall
