// Terminal and file logging for a run, and the stats.csv run log.
#pragma once

#include "cloudfall/export.hpp"

#include <fstream>
#include <string>
#include <vector>

#include "cloudfall/roles/integrator.hpp"
#include "cloudfall/state.hpp"

namespace cloudfall::core {

class CLOUDFALL_API RunLog final : public Log {
 public:
  RunLog() = default;
  void open_file(const std::string& path);  // also copy messages to this file
  void info(const std::string& message) override;
  void warn(const std::string& message) override;
  void progress(const std::string& line);  // terminal only (and the file)

 private:
  std::ofstream file_;
};

// Sums over particles, from one consistent instant (the integrator's DiagnosticView).
struct CLOUDFALL_API Totals {
  double e_kin = 0, e_therm = 0, e_pot = 0;
  double p[3] = {0, 0, 0}, l[3] = {0, 0, 0};
  double rho_max = 0, t_min = 0, t_max = 0, h_min = 0;
  double sum_m_abs_v = 0;  // for relative momentum errors
  double e_rad = 0;        // radiated energy at the same instant
};
CLOUDFALL_API Totals compute_totals(const State& s, const DiagnosticView& view);

class CLOUDFALL_API StatsWriter {
 public:
  // Header: step, time, dt, e_kin, e_therm, e_pot, e_rad, e_tot, px, py, pz, lx, ly, lz, rho_max,
  // t_min, t_max, h_min, wall_s, then one column per declared metric.
  void open(const std::string& path, const std::vector<std::string>& metrics);
  void write(const State& s, const Totals& t, double wall_s);
  void flush();

 private:
  std::ofstream out_;
  std::vector<std::string> metrics_;
};

}  // namespace cloudfall::core
