// What a module sees of the run: the particles, the units, the time, shared services.
#pragma once

#include <map>
#include <string>
#include <vector>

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

class CLOUDFALL_API State {
 public:
  State();
  ~State();

  Particles particles;
  UnitSystem units;
  Log* log = nullptr;

  double time = 0;     // code units
  double dt = 0;       // the step being taken
  long long step = 0;
  double e_rad = 0;    // energy removed by cooling so far, to the end of the last step (code units)
  double e_rad_last_step = 0;  // of which in the last step

  // The run's equation of state (null when none): cooling asks it for u(T, rho) in the implicit solve.
  const Eos* eos = nullptr;
  // The run's cooling module (null when none), for diagnostics that need a cooling time.
  const Cooling* cooling = nullptr;

  // Per-step numbers a module reports ("gravity.cycles", "cooling.evals_mean", ...). Declare a
  // metric once in setup(); its latest value is written as an extra stats.csv column.
  void declare_metric(const std::string& name, const std::string& doc);
  void set_metric(const std::string& name, double value);
  const std::vector<std::string>& metric_names() const { return metric_names_; }
  double metric(const std::string& name) const;
  const std::string& metric_doc(const std::string& name) const;

  // Scratch copy of u at the start of the step (filled by the integrator before an energy update).
  std::vector<double> u_start;

 private:
  std::vector<std::string> metric_names_;
  std::map<std::string, double> metrics_;
  std::map<std::string, std::string> metric_docs_;
};

}  // namespace cloudfall
