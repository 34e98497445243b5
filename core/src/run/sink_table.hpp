// sinks.csv (issue 13 item 3): the sink particles (Particles::sinks(), /PartType3) at every
// stats.csv row, one line per sink, in the same file mechanics as stats.csv and timebins.csv
// (whole lines, cut back to the checkpoint's length on resume).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cloudfall/particles.hpp"
#include "cloudfall/roles/integrator.hpp"
#include "cloudfall/state.hpp"
#include "cloudfall_core/run_log.hpp"

namespace cloudfall::core {

// Columns: step, time, id, mass, x, y, z, vx, vy, vz, then every registered output field of the
// sink set in the order declared, a vector as NAME_x, NAME_y, NAME_z (the core's own
// individual-step fields TimeBin and TimeStep left out). Positions and velocities are those of the
// stats.csv row's instant, the integrator's DiagnosticView of the sinks when it has one (the
// step's midpoint for the predictor-corrector), else the current arrays; step, time, mass and the
// registered fields are those at the end of the step, as stats.csv's step and time. The lines of
// one row are given to the kernel in one write(2), so that a killed run leaves every sink of an
// instant or none. Reals in the shortest form that reads back as the same double.
class CLOUDFALL_API SinkTable {
 public:
  // Whether a run writes sinks.csv, decided when it starts: its sink set has particles, or a
  // module declared a field on it (a run that can make sinks).
  static bool wanted(const ParticleSet& sinks);

  // A new file, its columns those of `sinks` now.
  void open(const std::string& path, const ParticleSet& sinks);
  // A resumed run: the file cut back to `length` bytes, its header checked against the columns of `sinks`.
  void reopen(const std::string& path, const ParticleSet& sinks, std::uint64_t length);
  bool is_open() const { return open_; }
  // The lines of one stats.csv row (none while there are no sinks); nothing when not open.
  void write(const State& s, const DiagnosticView& view);
  void flush();
  std::uint64_t bytes() const { return file_.bytes(); }

 private:
  void choose_columns(const ParticleSet& sinks);
  std::string header() const;
  StatsWriter file_;
  std::vector<FieldInfo> fields_;
  bool open_ = false;
};

}  // namespace cloudfall::core
