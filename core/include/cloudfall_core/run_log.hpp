// Terminal and file logging for a run, and the stats.csv run log.
#pragma once

#include "cloudfall/export.hpp"

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "cloudfall/roles/integrator.hpp"
#include "cloudfall/state.hpp"

namespace cloudfall::core {

// The SDK's Log for a run, through spdlog (kept out of this header): info and progress lines to
// standard output, warnings ("warning: ...") to standard error, every line also to the run.log
// file once open_file was called; debug lines to the file only, or also to the terminal when the
// environment has CLOUDFALL_LOG=debug.
class CLOUDFALL_API RunLog final : public Log {
 public:
  RunLog();
  ~RunLog() override;
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;
  void open_file(const std::string& path);  // also copy messages to this file (truncated)
  void info(const std::string& message) override;
  void warn(const std::string& message) override;
  void debug(const std::string& message) override;
  void progress(const std::string& line);  // a progress line: like info

 private:
  struct Sinks;
  std::unique_ptr<Sinks> sinks_;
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
