// The time-step loop of a run, new or resumed (issue 2 "Scheduler", issue 10 "Checkpoints").
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "checkpoint.hpp"
#include "cloudfall_core/snapshot.hpp"
#include "cloudfall_core/run_log.hpp"
#include "cloudfall_core/simulation.hpp"
#include "../parallel/rebalance.hpp"
#include "output_folder.hpp"
#include "sink_table.hpp"
#include "time_bins.hpp"

namespace cloudfall::core {

// Exit status of a run stopped at run.max_steps before run.end_time (a signal gives 128 + its number).
constexpr int kExitStoppedEarly = 4;

class RunLoop {
 public:
  RunLoop(PreparedRun& run, const RunOptions& options);
  ~RunLoop();

  // A new run: modules, particles and the first evaluation in memory, then (when nothing can fail
  // any more for want of a step) the output folder, its lock, run.log, stats.csv, snapshot_0000.
  int start();
  // A resumed run: `lock` already held on `dir`; `checkpoint` and its `particles` read from
  // `checkpoint_path`.
  int resume(const std::filesystem::path& dir, OutputLock lock, const std::string& checkpoint_path,
             Checkpoint checkpoint, Particles particles);

  void warn(const std::string& message) { log_.warn(message); }  // to run.log too, once open

 private:
  int guarded(const std::function<int()>& body);
  int start_run();
  int resume_run(const std::filesystem::path& dir, OutputLock lock, const std::string& checkpoint_path,
                 Checkpoint checkpoint, Particles particles);
  int loop();
  int finish_run(bool need_row);
  // Individual time steps (run_loop_individual.cpp).
  void check_individual();
  void declare_individual_metrics();
  double cycle_length() const;
  void assign_bins(bool everyone);
  void init_bins();
  void begin_cycle();
  void run_cycle();
  void record_cycle();
  std::string timebins_header() const;
  int loop_individual();
  double next_dt(std::string* limiter);
  SnapshotMeta snapshot_meta() const;
  void write_snapshot();
  void write_checkpoint();
  [[noreturn]] void stop_non_finite(const class NonFiniteError& e);
  void log_row();
  void declare_comm_metric();
  void progress(bool force);
  void apply_threads();
  double wall() const;

  PreparedRun& run_;
  const RunOptions& opts_;
  RunLog log_;
  ModuleSet ms_;
  Integrator* integrator_ = nullptr;
  std::unique_ptr<State> s_;
  std::filesystem::path dir_;
  OutputLock lock_;
  StatsWriter stats_;
  SinkTable sinks_;  // sinks.csv, when the run has or can make sinks (SinkTable::wanted)
  // The counters a checkpoint keeps.
  int snap_index_ = 0;
  int checkpoint_index_ = 0;
  double next_snap_ = 0;
  bool wrote_last_ = true;
  bool folder_ready_ = false;  // this run's folder exists (made by rank 0)
  MetricHandle comm_metric_;  // mpi.comm_seconds (several ranks)
  MetricHandle imbalance_metric_;  // mpi.imbalance (several ranks)
  double e0_ = 0;
  double wall_offset_ = 0;  // wall time of the run before this process (resumed runs)
  // This process's.
  double last_checkpoint_wall_ = 0;
  double last_progress_wall_ = -1e30;
  double progress_interval_ = 2;
  bool show_progress_ = true;
  std::chrono::steady_clock::time_point t0_;
  // Individual time steps.
  bool individual_ = false;
  Rebalancer rebalancer_;  // several ranks, global steps
  TimeBins bins_;
  std::vector<double> limits_[particle_type_count];
  StatsWriter timebins_;
  double cycle_start_ = 0;
  int max_bin_ = 0;
  long long woken_ = 0;
  double last_active_fraction_ = 1;  // updates / (sub-steps x particles) of the cycle so far, or the last
  struct {
    MetricHandle substeps, updates, active, woken, max_bin, cycle;
  } metrics_;
};

}  // namespace cloudfall::core
