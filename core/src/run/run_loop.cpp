#include "format_number.hpp"
#include "run_loop.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <cstdio>
#include <limits>
#include <sstream>

#include "cloudfall/comm.hpp"
#include "cloudfall_core/snapshot.hpp"
#include "cloudfall_core/state_control.hpp"
#include "core_driver.hpp"
#include "cloudfall_core/xdmf.hpp"
#include "finite_check.hpp"
#include "particle_copy.hpp"
#include "run_signals.hpp"
#include "sink_stage.hpp"
#include "../parallel/decomposition.hpp"

namespace fs = std::filesystem;

namespace cloudfall::core {

namespace {

constexpr const char* kCommMetric = "mpi.comm_seconds";


std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char b[64];
  if (s < 60) std::snprintf(b, sizeof b, "%.0fs", s);
  else if (s < 3600) std::snprintf(b, sizeof b, "%dm%02ds", int(s) / 60, int(s) % 60);
  else std::snprintf(b, sizeof b, "%dh%02dm", int(s) / 3600, (int(s) % 3600) / 60);
  return b;
}

// Text lists in a record: one entry per line (names and docs hold no newline).
std::string join_lines(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += s + "\n";
  return out;
}
std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string line; std::getline(is, line);) out.push_back(line);
  return out;
}

}  // namespace

RunLoop::RunLoop(PreparedRun& run, const RunOptions& options)
    : run_(run), opts_(options), s_(std::make_unique<State>()),
      individual_(run.config.run.get<std::string>("timesteps") == "individual"),
      rebalancer_(run.config.run.get<double>("rebalance"), run.config.run.get<long long>("rebalance_every")) {}

RunLoop::~RunLoop() = default;

// A fatal error reaches run.log (once it is open) as well as the terminal.
int RunLoop::guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    log_.record_error(e.what());
    if (!world().root() && folder_ready_) {  // rank 0 writes run.log; a failing rank adds its own line
      std::ofstream f(dir_ / "run.log", std::ios::app);
      if (f) f << "error: rank " << world().rank() << " of " << world().size() << ": " << e.what() << "\n";
    }
    throw;
  }
}

double RunLoop::wall() const {
  return wall_offset_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void RunLoop::apply_threads() {
  const long long threads = run_.config.run.get<long long>("threads");
  if (threads > 0) omp_set_num_threads(static_cast<int>(threads));
  const std::string mode = run_.config.run.get<std::string>("progress");
  const bool tty = isatty(fileno(stdout));
  show_progress_ = !opts_.quiet && mode != "never";
  progress_interval_ = run_.config.run.get<double>("progress_interval");
  if (progress_interval_ <= 0) progress_interval_ = (tty || mode == "always") ? 2.0 : 30.0;
}

SnapshotMeta RunLoop::snapshot_meta() const {
  SnapshotMeta meta;
  meta.time = s_->time();
  meta.step = s_->step();
  meta.config_yaml = run_.config.resolved_yaml;
  meta.units = s_->units;
  meta.code_version = CLOUDFALL_VERSION;
  meta.flag_cooling = ms_.first<Cooling>() != nullptr;  // GADGET's header flags tell the truth
  return meta;
}

void RunLoop::write_snapshot() {
  if (individual_) bins_.store(s_->particles);  // TimeBin, TimeStep: the steps that just ended
  const SnapshotMeta meta = snapshot_meta();
  const std::string path = (dir_ / snapshot_name(snap_index_)).string();
  core::write_snapshot(path, s_->particles, meta);  // every rank's particles, one file (docs/mpi.md §4)
  if (world().root()) {
    write_snapshot_xdmf(path);  // ParaView: snapshot_NNNN.xmf and the series snapshots.xmf
    update_xdmf_series(dir_.string());
  }
  ++snap_index_;
}

// A NaN or infinity appeared: the state as it is goes to diagnostic_step_NNNNNN.h5 (never over a
// snapshot), and the run stops with the report (the stage, the field, the particle IDs).
void RunLoop::stop_non_finite(const NonFiniteError& e) {
  if (world().distributed())  // the file is written by every rank together, and the others are not here
    throw Error(std::string(e.what()) + "; no diagnostic snapshot on several ranks (rerun on one to get it)");
  std::string where;
  try {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    char name[48];
    std::snprintf(name, sizeof name, "diagnostic_step_%06lld.h5", e.step());
    SnapshotMeta meta = snapshot_meta();
    meta.every_field = true;
    core::write_snapshot((dir_ / name).string(), s_->particles, meta);
    where = "; the state was written to " + (dir_ / name).string() + " for inspection";
  } catch (const Error& w) {
    where = "; the diagnostic snapshot could not be written: " + std::string(w.what());
  }
  throw Error(std::string(e.what()) + where);
}

// The checkpoint holds the state after the last step and the counters as they are now; stats.csv
// is flushed first so that its length on disk is the one recorded.
void RunLoop::write_checkpoint() {
  stats_.flush();
  sinks_.flush();
  if (individual_) {
    timebins_.flush();
    bins_.store(s_->particles);
  }
  Checkpoint c;
  c.code_version = CLOUDFALL_VERSION;
  c.config_yaml = run_.config.resolved_yaml;
  c.units = s_->units;
  ModuleState& k = c.core;
  k.put("time", s_->time());
  k.put("dt", s_->dt());
  k.put("step", s_->step());
  k.put("e_rad", s_->e_rad());
  k.put("e_rad_last_step", s_->e_rad_last_step());
  k.put("snapshot_index", snap_index_);
  k.put("checkpoint_index", checkpoint_index_ + 1);
  k.put("next_snapshot_time", next_snap_);
  k.put("wrote_last", wrote_last_);
  k.put("e0", e0_);
  k.put("stats_bytes", static_cast<long long>(stats_.bytes()));
  if (sinks_.is_open()) k.put("sinks_bytes", static_cast<long long>(sinks_.bytes()));
  k.put("wall_s", wall());
  k.put("ranks", static_cast<long long>(world().size()));  // the ranks that wrote it
  k.put("config_file", run_.config.file);
  k.put("config_dir", run_.config.dir);
  if (individual_) {
    k.put("cycle", bins_.cycle());
    k.put("timebins_bytes", static_cast<long long>(timebins_.bytes()));
  }
  std::vector<std::string> docs;
  std::vector<double> values;
  for (const auto& m : s_->metric_names()) {
    docs.push_back(s_->metric_doc(m));
    values.push_back(s_->metric(m));
  }
  c.metrics.put("names", join_lines(s_->metric_names()));
  c.metrics.put("docs", join_lines(docs));
  c.metrics.put("values", values);
  c.modules = save_module_states(ms_, *s_);
  const int index = checkpoint_index_ + 1;
  const fs::path path = dir_ / checkpoint_name(index);
  core::write_checkpoint(path.string(), s_->particles, c);
  checkpoint_index_ = index;
  last_checkpoint_wall_ = wall();
  // Keep this one and the one before it.
  if (world().root())
    for (const auto& f : numbered_files(dir_, "checkpoint"))
    if (f.index < index - 1) {
      std::error_code ec;
      fs::remove(f.path, ec);
    }
  log_.debug("checkpoint " + path.filename().string() + " at step " + std::to_string(s_->step()));
}

void RunLoop::declare_comm_metric() {
  comm_metric_ = s_->declare_metric(kCommMetric, "several ranks: wall time rank 0 has spent in communication and in "
                                                 "waiting for the other ranks, since the start [s]");
  imbalance_metric_ = s_->declare_metric("mpi.imbalance", "several ranks: the busiest rank's compute time over the "
                                                          "mean, less 1, at the last test of run.rebalance");
}

void RunLoop::log_row() {
  if (comm_metric_.valid()) s_->set_metric(comm_metric_, world().seconds());
  const DiagnosticView view = integrator_->diagnostic_view();
  stats_.write(*s_, compute_totals(*s_, view), wall());
  sinks_.write(*s_, view);
}

void RunLoop::progress(bool force) {
  const double w = wall();
  bool due = show_progress_ && (force || w - last_progress_wall_ >= progress_interval_);
  if (world().distributed()) due = world().broadcast(due ? 1LL : 0LL) != 0;  // rank 0's clock decides for all
  if (!due) return;
  last_progress_wall_ = w;
  const double end = run_.config.run.get<double>("end_time");
  const long long max_steps = run_.config.run.get<long long>("max_steps");
  const double frac =
      std::max(end > 0 ? s_->time() / end : 1.0, max_steps > 0 ? double(s_->step()) / max_steps : 1.0);
  const double eta = frac > 0 ? w * (1 - frac) / frac : NAN;
  Totals t = compute_totals(*s_, integrator_->diagnostic_view());
  const double e = t.e_kin + t.e_therm + t.e_pot;
  std::ostringstream os;
  os << "step " << s_->step() << "  t " << fmt("%.5g", s_->time()) << "  dt " << fmt("%.3g", s_->dt()) << "  E "
     << fmt("%.6g", e) << "  rho_max " << fmt("%.4g", t.rho_max);
  if (individual_)
    os << "  active " << fmt("%.3g", 100 * last_active_fraction_) << "% (cycle)  bins 0-" << max_bin_;
  os << "  wall " << duration(w) << "  left " << duration(eta);
  log_.progress(os.str());
}

// The next step: the modules' limit times the integrator's factor, capped by run.dt_max, landing
// exactly on the next output time.
double RunLoop::next_dt(std::string* limiter) {
  const RunConfig& cfg = run_.config;
  const double end = cfg.run.get<double>("end_time");
  const double dt_max = cfg.run.get<double>("dt_max");
  const double dt_min = cfg.run.get<double>("dt_min");
  CoreDriver driver(ms_);
  double limit = driver.dt_limit(*s_, limiter);
  if (world().distributed()) {  // the smallest over every rank's particles
    const double global = world().min(limit);
    if (global < limit) *limiter += " (its limit on another rank)";
    limit = global;
  }
  double dt = limit * integrator_->dt_factor();
  if (dt_max < dt) {
    dt = dt_max;
    *limiter = "run.dt_max";
  }
  if (!std::isfinite(dt))
    throw ConfigError(cfg.file + ": run.dt_max: no module limits the time step; set run.dt_max (code units)");
  const double stop = std::min(end, next_snap_);
  if (s_->time() + dt >= stop * (1 - 1e-12)) dt = stop - s_->time();  // land exactly on outputs
  else if (s_->time() + 1.5 * dt > stop) dt = 0.5 * (stop - s_->time());  // avoid a sliver step
  if (dt < dt_min)
    throw Error("time step " + fmt("%.3g", dt) + " (limited by " + *limiter + ") fell below run.dt_min = " +
                fmt("%.3g", dt_min) + " at t = " + fmt("%.6g", s_->time()));
  return dt;
}

int RunLoop::start() {
  return guarded([&] { return start_run(); });
}

int RunLoop::start_run() {
  const RunConfig& cfg = run_.config;
  dir_ = fs::path(cfg.output.get<std::string>("dir"));
  const bool overwrite = cfg.output.get<bool>("overwrite");
  check_output_dir(dir_, overwrite, cfg.output);  // early: before the set-up's work
  world().barrier();  // every rank has looked before rank 0 creates anything
  apply_threads();

  // Everything that can fail for want of particles, modules or a step, before anything is written.
  log_.info("cloudfall " CLOUDFALL_VERSION ": " + cfg.file + " -> " + dir_.string() + " (" +
            std::to_string(omp_get_max_threads()) + " threads)");
  for (const auto& w : run_.plugins->warnings()) log_.warn(w);
  for (const auto& w : cfg.warnings) log_.warn(w);  // switched-off roles' keys, "[fallback-mismatch] ..."
  ms_ = create_modules(run_, log_);
  integrator_ = ms_.first<Integrator>();
  if (individual_) check_individual();
  StateControl::set_output_dir(*s_, dir_.string());
  t0_ = std::chrono::steady_clock::now();
  try {
    initialise_state(ms_, *s_, run_.units, log_, individual_);
  } catch (const NonFiniteError& e) {  // the initial state itself: the folder only for the diagnostic file
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (!ec) lock_ = OutputLock(dir_);
    stop_non_finite(e);
  }
  const double interval = cfg.output.get<double>("snapshot_interval");
  next_snap_ = interval > 0 ? interval : std::numeric_limits<double>::infinity();
  if (world().distributed()) declare_comm_metric();
  if (individual_) {
    declare_individual_metrics();
    init_bins();
  }
  if (cfg.run.get<long long>("max_steps") > 0 && s_->time() < cfg.run.get<double>("end_time")) {
    std::string limiter;
    if (individual_) begin_cycle();  // every particle's first step, or the refusal
    else (void)next_dt(&limiter);    // a run that cannot take its first step writes nothing
  }

  if (world().root()) {  // the folder and its tables are rank 0's (docs/mpi.md §4)
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) cfg.output.error("dir", "cannot create '" + dir_.string() + "': " + ec.message());
    lock_ = OutputLock(dir_);
    check_output_dir(dir_, overwrite, cfg.output);  // again, now that no other run can write here
    remove_stale_temporaries(dir_);
    log_.open_file((dir_ / "run.log").string());
    write_file_atomically(dir_ / "config.resolved.yaml", cfg.resolved_yaml);
    stats_.open((dir_ / "stats.csv").string(), s_->metric_names());
    if (individual_) timebins_.open_table((dir_ / "timebins.csv").string(), timebins_header());
    if (SinkTable::wanted(s_->particles.sinks())) sinks_.open((dir_ / "sinks.csv").string(), s_->particles.sinks());
  }
  world().barrier();  // the folder exists for every rank's part of the first snapshot
  folder_ready_ = true;
  log_row();
  write_snapshot();
  {
    Totals t = compute_totals(*s_, {});
    e0_ = t.e_kin + t.e_therm + t.e_pot;
  }
  wrote_last_ = true;
  last_checkpoint_wall_ = wall();
  return loop();
}

int RunLoop::resume(const fs::path& dir, OutputLock lock, const std::string& checkpoint_path, Checkpoint c,
                    Particles particles) {
  return guarded([&] { return resume_run(dir, std::move(lock), checkpoint_path, std::move(c), std::move(particles)); });
}

int RunLoop::resume_run(const fs::path& dir, OutputLock lock, const std::string& checkpoint_path, Checkpoint c,
                        Particles particles) {
  const RunConfig& cfg = run_.config;
  dir_ = dir;
  lock_ = std::move(lock);
  apply_threads();
  const ModuleState& k = c.core;
  log_.info("cloudfall " CLOUDFALL_VERSION ": resuming " + dir_.string() + " from " +
            fs::path(checkpoint_path).filename().string() + " at step " + std::to_string(k.integer("step")) +
            ", t = " + fmt("%.6g", k.real("time")) + " (" + std::to_string(omp_get_max_threads()) + " threads)");
  for (const auto& w : run_.plugins->warnings()) log_.warn(w);
  ms_ = create_modules(run_, log_);
  integrator_ = ms_.first<Integrator>();

  // initialise_state's order, with the checkpoint's particles in place of the initial conditions
  // and restore_state in place of the first evaluation.
  State& s = *s_;
  s.units = run_.units;
  s.log = &log_;
  StateControl::set_output_dir(s, dir_.string());
  for (const auto& [name, mod] : ms_.all()) stage(name, "declare_fields", s, [&] { mod->declare_fields(s.particles); });
  if (individual_) {
    check_individual();
    if (!k.has("cycle"))
      throw Error(checkpoint_path + " was written by a run with run.timesteps: global; resume it with global steps "
                  "(or start a new run with individual ones)");
    declare_time_step_fields(s.particles);
  } else if (k.has("cycle")) {
    throw Error(checkpoint_path + " was written by a run with run.timesteps: individual; resume it with individual "
                "steps (or start a new run with global ones)");
  }
  if (world().distributed()) {  // every rank read it whole: each keeps its piece (docs/mpi.md §2)
    const std::size_t total = particles.total_size();
    const std::size_t mine = keep_rank_share(particles, world());
    log_.info("decomposition: " + std::to_string(total) + " particles on " + std::to_string(world().size()) +
              " ranks along a Morton curve; rank 0 holds " + std::to_string(mine));
  }
  // Each type in ID order, as the initial conditions made it (a checkpoint of several ranks holds
  // them rank by rank): the order every sum of a one-rank run follows (docs/mpi.md §5).
  if (k.has("ranks") && k.integer("ranks") > 1)
    for (ParticleType t : all_particle_types) particles.of(t).sort_by_id();
  take_particle_entries(c, particles, checkpoint_path);  // the modules' per-particle records, this rank's
  adopt_particles(particles, s.particles, checkpoint_path);
  s.eos = ms_.first<Eos>();
  s.cooling = ms_.first<Cooling>();
  for (const auto& [name, mod] : ms_.all()) stage(name, "setup", s, [&] { mod->setup(s); });
  if (c.modules.size() != ms_.modules.size())
    throw Error(checkpoint_path + " holds the state of " + std::to_string(c.modules.size()) +
                " modules; the run's configuration makes " + std::to_string(ms_.modules.size()));
  for (std::size_t i = 0; i < c.modules.size(); ++i) {
    const LoadedModule& lm = ms_.modules[i];
    if (lm.role != c.modules[i].role || lm.name() != c.modules[i].plugin)
      throw Error(checkpoint_path + ": module " + std::to_string(i) + " is " + c.modules[i].role + " '" +
                  c.modules[i].plugin + "' in the checkpoint but " + lm.role + " '" + lm.name() + "' now");
    stage(lm.name(), "restore_state", s, [&] { lm.get()->restore_state(c.modules[i].state); });
  }
  StateControl::set_time(s, k.real("time"));
  StateControl::set_dt(s, k.real("dt"));
  StateControl::set_step(s, k.integer("step"));
  StateControl::set_radiated(s, k.real("e_rad"), k.real("e_rad_last_step"));
  const std::vector<std::string> names = split_lines(c.metrics.text("names"));
  // A run started on several ranks has the communication column, on however many it continues.
  if (std::find(names.begin(), names.end(), kCommMetric) != names.end()) declare_comm_metric();
  if (individual_) declare_individual_metrics();
  const std::vector<std::string> docs = split_lines(c.metrics.text("docs"));
  const std::vector<double>& values = c.metrics.reals("values");
  if (names != s.metric_names() || docs.size() != names.size() || values.size() != names.size())
    throw Error(checkpoint_path + ": the modules now declare other metrics (stats.csv columns) than the checkpoint's");
  for (std::size_t i = 0; i < names.size(); ++i) s.set_metric(s.declare_metric(names[i], docs[i]), values[i]);
  snap_index_ = static_cast<int>(k.integer("snapshot_index"));
  checkpoint_index_ = static_cast<int>(k.integer("checkpoint_index"));
  next_snap_ = k.real("next_snapshot_time");
  wrote_last_ = k.flag("wrote_last");
  e0_ = k.real("e0");
  wall_offset_ = k.real("wall_s");
  t0_ = std::chrono::steady_clock::now();
  // output.snapshot_interval may have been changed with --set: the next output time stays, later
  // ones follow the new interval.
  const double interval = cfg.output.get<double>("snapshot_interval");
  if (!(interval > 0)) next_snap_ = std::numeric_limits<double>::infinity();

  // The folder as it was at the checkpoint: later snapshots (and their XDMF) removed, to be written
  // again; stats.csv cut back to the checkpoint's rows; run.log appended to.
  world().barrier();  // every rank has read the folder's checkpoint before rank 0 changes the folder
  if (world().root()) {
    remove_stale_temporaries(dir_);
    for (const auto& f : numbered_files(dir_, "snapshot"))
      if (f.index >= snap_index_) {
        std::error_code ec;
        fs::remove(f.path, ec);
        fs::path xmf = f.path;
        fs::remove(xmf.replace_extension(".xmf"), ec);
      }
    log_.open_file((dir_ / "run.log").string(), /*append=*/true);
    write_file_atomically(dir_ / "config.resolved.yaml", cfg.resolved_yaml);
    stats_.reopen((dir_ / "stats.csv").string(), s.metric_names(), static_cast<std::uint64_t>(k.integer("stats_bytes")));
    if (k.has("sinks_bytes"))  // a checkpoint without it: a run without sinks.csv (or from before it existed)
      sinks_.reopen((dir_ / "sinks.csv").string(), s.particles.sinks(), static_cast<std::uint64_t>(k.integer("sinks_bytes")));
  }
  folder_ready_ = true;
  if (individual_) {
    init_bins();
    timebins_.reopen_table((dir_ / "timebins.csv").string(), timebins_header(),
                           static_cast<std::uint64_t>(k.integer("timebins_bytes")));
    cycle_start_ = s.time();
    const double d = cycle_length();
    bins_.begin_cycle(d > 0 ? d : k.real("cycle"));
    bins_.load(s.particles);
  }
  last_checkpoint_wall_ = wall();
  return loop();
}

int RunLoop::loop() {
  if (individual_) return loop_individual();
  const RunConfig& cfg = run_.config;
  RunSignals signals;
  const double end = cfg.run.get<double>("end_time");
  const long long max_steps = cfg.run.get<long long>("max_steps");
  const double interval = cfg.output.get<double>("snapshot_interval");
  const long long log_every = cfg.output.get<long long>("log_interval_steps");
  const double checkpoint_every = cfg.output.get<double>("checkpoint_every");
  CoreDriver driver(ms_);
  State& s = *s_;
  progress(true);
  SinkStage sinks(ms_);
  while (s.step() < max_steps && s.time() < end * (1 - 1e-12)) {
    try {
      sinks.run(s);  // creation and accretion at the start of the step (roles/sinks.hpp)
    } catch (const NonFiniteError& e) {
      stop_non_finite(e);
    }
    std::string limiter = "run.dt_max";
    const double dt = next_dt(&limiter);
    StateControl::set_dt(s, dt);
    try {
      const std::string& name = ms_.find(integrator_)->name();
      stage(name, "step", s, [&] { integrator_->step(s, driver, dt); });
      require_finite(s, name, "step");  // what the integrator itself wrote (drift, kick)
      StateControl::advance(s, dt);
      driver.run_stage(Stage::AfterStep, s);
      driver.run_stage(Stage::Analyse, s);
    } catch (const NonFiniteError& e) {
      stop_non_finite(e);
    }
    if (s.step() % log_every == 0) log_row();
    wrote_last_ = false;
    if (s.time() >= next_snap_ * (1 - 1e-12)) {
      write_snapshot();
      stats_.flush();
      wrote_last_ = true;
      while (next_snap_ <= s.time() * (1 + 1e-12)) next_snap_ += interval;
      progress(true);
    } else {
      progress(false);
    }
    // A signal reaches every rank (mpirun forwards it), not necessarily in the same step: the
    // largest pending one decides for all.
    if (const int sig = static_cast<int>(world().max(static_cast<long long>(RunSignals::pending())))) {
      write_checkpoint();
      log_.info(std::string(RunSignals::name(sig)) + " received: stopped after step " + std::to_string(s.step()) +
                " at t = " + fmt("%.6g", s.time()) + "; checkpoint " + checkpoint_name(checkpoint_index_) +
                " written; continue with: cloudfall resume " + dir_.string());
      return 128 + sig;
    }
    bool due = checkpoint_every > 0 && wall() - last_checkpoint_wall_ >= checkpoint_every;
    if (world().distributed()) due = world().broadcast(due ? 1LL : 0LL) != 0;  // rank 0's clock decides
    if (due) write_checkpoint();
    if (s.time() < end * (1 - 1e-12) && s.step() < max_steps) {  // a full synchronisation: the ranks' work evened out
      rebalancer_.after_step(s, ms_, log_);
      if (imbalance_metric_.valid()) s.set_metric(imbalance_metric_, rebalancer_.last_imbalance());
    }
  }
  return finish_run(s.step() % log_every != 0);
}

int RunLoop::finish_run(bool need_row) {
  const RunConfig& cfg = run_.config;
  const double end = cfg.run.get<double>("end_time");
  const long long max_steps = cfg.run.get<long long>("max_steps");
  State& s = *s_;
  // The final checkpoint holds the state before the end-of-run row and snapshot, so that a resume
  // extending the run (--set run.end_time=...) rewrites neither.
  write_checkpoint();
  if (need_row) log_row();
  if (!wrote_last_) write_snapshot();
  stats_.flush();
  sinks_.flush();
  if (individual_) timebins_.flush();
  for (const auto& [name, mod] : ms_.all()) stage(name, "finish", s, [&] { mod->finish(s); });
  Totals t = compute_totals(s, integrator_->diagnostic_view());
  const double e = t.e_kin + t.e_therm + t.e_pot;
  progress(true);
  const std::string summary = std::to_string(s.step()) + " steps to t = " + fmt("%.6g", s.time()) + " in " +
                              duration(wall()) + "; " + std::to_string(snap_index_) +
                              " snapshots; energy change (E + E_rad - E0)/|E0| = " +
                              fmt("%.3e", e0_ != 0 ? (e + t.e_rad - e0_) / std::abs(e0_) : 0.0);
  if (max_steps > 0 && s.step() >= max_steps && s.time() < end * (1 - 1e-12)) {
    log_.warn("stopped early: run.max_steps = " + std::to_string(max_steps) + " reached before run.end_time = " +
              fmt("%.6g", end) + "; " + summary + "; continue with: cloudfall resume " + dir_.string() +
              " --set run.max_steps=" + std::to_string(2 * max_steps));
    return kExitStoppedEarly;
  }
  log_.info("done: " + summary);
  return 0;
}

}  // namespace cloudfall::core
