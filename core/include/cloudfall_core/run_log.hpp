// Terminal and file logging for a run, and the stats.csv run log.
#pragma once

#include "cloudfall/export.hpp"

#include <cstdint>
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
  // Also copy messages to this file, from now on and every message logged before (kept in memory
  // until a file is opened): truncated, or appended to when resuming a run. A write to it that
  // fails (a full disk) makes the next message throw cloudfall::Error naming the file.
  void open_file(const std::string& path, bool append = false);
  // A fatal error, for the file only (the command line prints it to the terminal itself).
  void record_error(const std::string& message);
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
  double p[3] = {0, 0, 0};
  double l[3] = {0, 0, 0};  // sum of m r x v over every type, plus the Spin field of non-gas types (kSpinField)
  double rho_max = 0, t_min = 0, t_max = 0, h_min = 0;
  double sum_m_abs_v = 0;  // for relative momentum errors
  double e_rad = 0;        // radiated energy at the same instant
};
CLOUDFALL_API Totals compute_totals(const State& s, const DiagnosticView& view);

// stats.csv: one row per output.log_interval_steps steps. Each row is formatted whole and given to
// the kernel in one write(2), so that a process killed at any moment (SIGKILL included) leaves whole
// lines only; a failed write (a full disk) throws cloudfall::Error naming the file.
class CLOUDFALL_API StatsWriter {
 public:
  StatsWriter() = default;
  ~StatsWriter();
  StatsWriter(const StatsWriter&) = delete;
  StatsWriter& operator=(const StatsWriter&) = delete;
  // A new file. Header: step, time, dt, e_kin, e_therm, e_pot, e_rad, e_tot, px, py, pz, lx, ly,
  // lz, rho_max, t_min, t_max, h_min, wall_s, then one column per declared metric.
  void open(const std::string& path, const std::vector<std::string>& metrics);
  // A resumed run: the file cut back to `length` bytes (what it held at the checkpoint), its header
  // checked against these columns, rows appended after it.
  void reopen(const std::string& path, const std::vector<std::string>& metrics, std::uint64_t length);
  void write(const State& s, const Totals& t, double wall_s);
  // The same file mechanics for another table (timebins.csv): a header line of one's own, and
  // whole rows given as text (each ending in a newline).
  void open_table(const std::string& path, const std::string& header_line);
  void reopen_table(const std::string& path, const std::string& header_line, std::uint64_t length);
  void write_row(const std::string& row) { append(row); }
  void flush();                                 // to the disk (fdatasync)
  std::uint64_t bytes() const { return bytes_; }  // the file's length so far

 private:
  void append(const std::string& text);
  std::string header(const std::vector<std::string>& metrics) const;
  int fd_ = -1;
  std::string path_;
  std::vector<std::string> metrics_;
  std::uint64_t bytes_ = 0;
};

}  // namespace cloudfall::core
