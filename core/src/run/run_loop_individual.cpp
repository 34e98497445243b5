// The time-step loop with individual (block) time steps (issue 12; docs/timesteps.md): cycles from
// one full synchronisation to the next, each cut into sub-steps at which the particles whose step
// ends are evaluated and given their next step. Rows of stats.csv and timebins.csv, snapshots and
// checkpoints fall on full synchronisations, where every particle's state belongs to one time.
#include <algorithm>
#include <cmath>
#include <limits>

#include "cloudfall/comm.hpp"
#include "format_number.hpp"
#include "cloudfall_core/state_control.hpp"
#include "core_driver.hpp"
#include "finite_check.hpp"
#include "run_loop.hpp"
#include "run_signals.hpp"
#include "sink_stage.hpp"

namespace fs = std::filesystem;

namespace cloudfall::core {

namespace {

// The roles whose modules must follow the active-set contract: those of an evaluation stage,
// cooling (its update runs per particle) and the integrator (its kicks do).
bool needs_individual_support(const LoadedModule& lm) {
  if (lm.role == Cooling::role || lm.role == Integrator::role) return true;
  for (Stage st : role_info(lm.role).stages)
    for (Stage e : kEvaluationStages)
      if (st == e) return true;
  return false;
}

}  // namespace

// Refuses, before anything is computed, a run whose modules or limiter cannot do individual steps.
void RunLoop::check_individual() {
  const RunConfig& cfg = run_.config;
  const long long f = cfg.run.get<long long>("timestep_limiter");
  if (f != 0 && (f < 2 || (f & (f - 1)) != 0))
    cfg.run.error("timestep_limiter", "must be a power of two (2, 4, 8, ...) or 0 (off), not " + std::to_string(f));
  if (!std::isfinite(cfg.run.get<double>("dt_max")) && !(cfg.output.get<double>("snapshot_interval") > 0))
    log_.warn(cfg.file + ": run.timesteps: individual with neither run.dt_max nor output.snapshot_interval: the whole "
              "run is one cycle, so stats.csv gets its rows, and a signal its checkpoint, only at the end; set "
              "run.dt_max to the interval at which every particle should be synchronised");
  for (const auto& lm : ms_.modules)
    if (needs_individual_support(lm) && !lm.get()->supports_individual_steps())
      throw ConfigError(cfg.file + ": run.timesteps: individual: " + lm.role + " plugin '" + lm.name() +
                        "' does not support individual time steps (it computes for every particle at every "
                        "evaluation); use run.timesteps: global, or another " + lm.role + " plugin that does");
}

void RunLoop::declare_individual_metrics() {
  State& s = *s_;
  metrics_.substeps = s.declare_metric("timesteps.substeps", "individual steps: sub-steps of the cycle that ended at this row");
  metrics_.updates = s.declare_metric("timesteps.updates",
                                      "individual steps: particle updates (active particles summed over the sub-steps) of the cycle");
  metrics_.active = s.declare_metric("timesteps.active_fraction",
                                     "individual steps: updates / (sub-steps x particles) of the cycle");
  metrics_.woken = s.declare_metric("timesteps.woken", "individual steps: particles the limiter moved to a shorter step in the cycle");
  metrics_.max_bin = s.declare_metric("timesteps.max_bin", "individual steps: the highest bin occupied in the cycle (its step: cycle / 2^bin)");
  metrics_.cycle = s.declare_metric("timesteps.cycle", "individual steps: the length of the cycle (code time)");
}

// The next cycle: run.dt_max, the snapshot interval, what is left to the next output or the end.
double RunLoop::cycle_length() const {
  const RunConfig& cfg = run_.config;
  const double end = cfg.run.get<double>("end_time");
  const double interval = cfg.output.get<double>("snapshot_interval");
  double d = cfg.run.get<double>("dt_max");
  if (interval > 0) d = std::min(d, interval);
  d = std::min({d, end - s_->time(), next_snap_ - s_->time()});
  return d;
}

// New steps for the particles whose step has just ended (every particle at the start of a cycle):
// the modules' per-particle limits times the integrator's factor.
void RunLoop::assign_bins(bool everyone) {
  State& s = *s_;
  const RunConfig& cfg = run_.config;
  const double factor = integrator_->dt_factor();
  const double dt_min = cfg.run.get<double>("dt_min");
  for (ParticleType t : all_particle_types) {
    const std::size_t n = s.particles.of(t).size();
    if (n == 0) continue;
    std::vector<double>& limit = limits_[static_cast<int>(t)];
    limit.assign(n, std::numeric_limits<double>::infinity());
    for (const auto& [name, mod] : ms_.all()) {
      stage(name, "dt_limits", s, [&, mod = mod] { mod->dt_limits(s, t, limit.data()); });
    }
    for (double& l : limit) {
      if (!(l > 0)) throw Error("a module asked for a time step of " + std::to_string(l) + " for a " +
                                particle_type_name(t) + " particle at t = " + fmt("%.6g", s.time()));
      l *= factor;
    }
    const TimeBins::Refusal r = bins_.assign(t, limit.data(), everyone);
    if (r.refused) {
      // Which module: the one whose own limit for that particle is smallest.
      std::string who = "run.dt_max";
      double best = std::numeric_limits<double>::infinity();
      for (const auto& [name, mod] : ms_.all()) {
        std::vector<double> one(n, std::numeric_limits<double>::infinity());
        mod->dt_limits(s, t, one.data());
        if (one[r.index] < best) best = one[r.index], who = name;
      }
      throw Error("individual time steps: " + std::string(particle_type_name(t)) + " particle " +
                  std::to_string(s.particles.of(t).id[r.index]) + " needs a step of " + fmt("%.3g", r.limit) +
                  " (limited by " + who + ") at t = " + fmt("%.6g", s.time()) + ", below the cycle " +
                  fmt("%.3g", bins_.cycle()) + " / 2^run.max_bins (" + std::to_string(bins_.max_bins()) +
                  "); raise run.max_bins (up to 56) or lower run.dt_max");
    }
    if (dt_min > 0)
      for (std::size_t i = 0; i < n; ++i)
        if (bins_.step(t, i) < dt_min)
          throw Error("time step " + fmt("%.3g", bins_.step(t, i)) + " of " + particle_type_name(t) + " particle " +
                      std::to_string(s.particles.of(t).id[i]) + " fell below run.dt_min = " + fmt("%.3g", dt_min) +
                      " at t = " + fmt("%.6g", s.time()));
  }
}

void RunLoop::init_bins() {
  const RunConfig& cfg = run_.config;
  bins_.init(s_->particles, static_cast<int>(cfg.run.get<long long>("max_bins")),
             static_cast<int>(std::lround(std::log2(std::max<long long>(1, cfg.run.get<long long>("timestep_limiter"))))));
}

// Opens a cycle at a full synchronisation (time < end): the sinks module's creation and accretion
// (the particle counts may change: every particle is between steps), the cycle's length, every
// particle's bin.
void RunLoop::begin_cycle() {
  bool changed = SinkStage(ms_).run(*s_);
  // Every rank starts its bins again when any rank's particles changed, as one rank does for all
  // (the replicated sinks' steps stay the same on every rank).
  if (world().distributed()) changed = world().max(changed ? 1LL : 0LL) != 0;
  if (changed) init_bins();
  const double d = cycle_length();
  if (!std::isfinite(d))
    throw ConfigError(run_.config.file + ": run.dt_max: no module limits the time step; set run.dt_max (code units)");
  bins_.begin_cycle(d);
  cycle_start_ = s_->time();
  assign_bins(true);
  (void)bins_.apply_wakes([](std::size_t, double, double, double) {});  // clears: nobody is mid-step
  max_bin_ = bins_.highest_bin();
}

// One cycle, to the next full synchronisation.
void RunLoop::run_cycle() {
  State& s = *s_;
  CoreDriver driver(ms_);
  const std::string& name = ms_.find(integrator_)->name();
  std::size_t total = bins_.total();
  SinkStage sinks(ms_);
  while (!bins_.at_cycle_end()) {
    StateControl::set_active(s, bins_.starting_view());
    stage(name, "open_steps", s, [&] { integrator_->open_steps(s, driver); });
    // The earliest end of any rank's step: every rank's clock moves together (docs/mpi.md §3).
    const std::int64_t next = world().distributed() ? -world().max(-static_cast<long long>(bins_.next_end()))
                                                    : bins_.next_end();
    const double dt = static_cast<double>(next - bins_.now()) * bins_.tick();
    StateControl::set_dt(s, dt);
    stage(name, "drift", s, [&] { integrator_->drift(s, driver, dt); });
    bins_.advance_to(next);
    StateControl::set_time(s, cycle_start_ + static_cast<double>(next) * bins_.tick());
    const ActiveSet view = bins_.ending_view();
    StateControl::set_active(s, view);
    driver.evaluate(s);
    stage(name, "close_steps", s, [&] { integrator_->close_steps(s, driver); });
    require_finite(s, name, "close_steps");
    std::size_t active = 0;  // this rank's own (a replicated type's on rank 0), as total
    for (ParticleType t : all_particle_types)
      if (world().owns(t)) active += view.of(t).count;
    if (view.all()) active = total;
    bins_.count_substep(active);
    last_active_fraction_ = static_cast<double>(bins_.updates()) /
                            (static_cast<double>(total) * static_cast<double>(bins_.substeps()));
    StateControl::set_step(s, s.step() + 1);
    if (bins_.at_cycle_end()) break;
    // Sinks at the sub-step: the module accretes and creates among the particles whose step ended
    // now (roles/sinks.hpp); the survivors keep their steps, a new sink gets one below.
    SinkStage::Changes changes;
    if (sinks.present() && sinks.run(s, &changes)) {
      for (ParticleType t : all_particle_types)
        if (changes.changed[static_cast<int>(t)]) bins_.keep(t, changes.kept[static_cast<int>(t)]);
      StateControl::set_active(s, bins_.ending_view());
      total = bins_.total();
    }
    assign_bins(false);
    woken_ += bins_.apply_wakes([&](std::size_t j, double dt_old, double dt_new, double elapsed) {
      integrator_->shorten_step(s, ParticleType::Gas, j, dt_old, dt_new, elapsed);
    });
    max_bin_ = std::max(max_bin_, bins_.highest_bin());
    progress(false);
  }
  // Every particle's step ended here: the next evaluations are for everyone until bins are given.
  ActiveSet everyone;
  everyone.individual = true;
  StateControl::set_active(s, everyone);
  driver.run_stage(Stage::AfterStep, s);
  driver.run_stage(Stage::Analyse, s);
}

// The statistics of the cycle just ended, into the metrics and timebins.csv.
void RunLoop::record_cycle() {
  State& s = *s_;
  const Comm& w = world();  // the counts over every rank (the sub-steps are the same on each)
  const double total = static_cast<double>(w.sum(static_cast<long long>(bins_.total())));
  const long long updates = w.sum(bins_.updates());
  const long long woken = w.sum(static_cast<long long>(woken_));
  max_bin_ = static_cast<int>(w.max(static_cast<long long>(max_bin_)));
  std::vector<long long> occupancy = bins_.occupancy();
  for (long long& c : occupancy) c = w.sum(c);
  s.set_metric(metrics_.substeps, static_cast<double>(bins_.substeps()));
  s.set_metric(metrics_.updates, static_cast<double>(updates));
  s.set_metric(metrics_.active,
               bins_.substeps() > 0 ? static_cast<double>(updates) / (total * static_cast<double>(bins_.substeps())) : 1.0);
  s.set_metric(metrics_.woken, static_cast<double>(woken));
  s.set_metric(metrics_.max_bin, max_bin_);
  s.set_metric(metrics_.cycle, bins_.cycle());
  std::string row = std::to_string(s.step()) + "," + fmt("%.17g", s.time()) + "," + fmt("%.17g", bins_.cycle()) + "," +
                    std::to_string(bins_.substeps()) + "," + std::to_string(updates) + "," + std::to_string(woken);
  for (long long c : occupancy) row += "," + std::to_string(c);
  timebins_.write_row(row + "\n");
  bins_.reset_counts();
  woken_ = 0;
}

std::string RunLoop::timebins_header() const {
  std::string h = "step,time,cycle,substeps,updates,woken";
  for (int b = 0; b <= bins_.max_bins(); ++b) h += ",bin_" + std::to_string(b);
  return h + "\n";
}

int RunLoop::loop_individual() {
  const RunConfig& cfg = run_.config;
  RunSignals signals;
  const double end = cfg.run.get<double>("end_time");
  const long long max_steps = cfg.run.get<long long>("max_steps");
  const double interval = cfg.output.get<double>("snapshot_interval");
  const long long log_every = cfg.output.get<long long>("log_interval_steps");
  const double checkpoint_every = cfg.output.get<double>("checkpoint_every");
  State& s = *s_;
  progress(true);
  long long cycles = 0;
  while (s.step() < max_steps && s.time() < end * (1 - 1e-12)) {
    try {
      run_cycle();
    } catch (const NonFiniteError& e) {
      stop_non_finite(e);
    }
    ++cycles;
    record_cycle();
    if (cycles % log_every == 0) log_row();
    wrote_last_ = false;
    if (s.time() >= next_snap_ * (1 - 1e-12)) {
      write_snapshot();
      stats_.flush();
      wrote_last_ = true;
      while (next_snap_ <= s.time() * (1 + 1e-12)) next_snap_ += interval;
    }
    if (s.time() < end * (1 - 1e-12)) {
      begin_cycle();
      // A full synchronisation, the new cycle's bins given (the limiter's last wake-ups in them):
      // the ranks' work evened out, each particle's bin going with it (TimeBin, TimeStep).
      if (world().distributed() && s.step() < max_steps) {
        bins_.store(s.particles);
        if (rebalancer_.after_step(s, ms_, log_)) {
          const double cycle = bins_.cycle();
          init_bins();
          bins_.begin_cycle(cycle);
          bins_.load(s.particles);
        }
        if (imbalance_metric_.valid()) s.set_metric(imbalance_metric_, rebalancer_.last_imbalance());
      }
    }
    progress(wrote_last_);
    // A signal reaches every rank, not necessarily in the same cycle: the largest pending one decides.
    if (const int sig = static_cast<int>(world().max(static_cast<long long>(RunSignals::pending())))) {
      write_checkpoint();
      log_.info(std::string(RunSignals::name(sig)) + " received: stopped at the full synchronisation after step " +
                std::to_string(s.step()) + " at t = " + fmt("%.6g", s.time()) + "; checkpoint " +
                checkpoint_name(checkpoint_index_) + " written; continue with: cloudfall resume " + dir_.string());
      return 128 + sig;
    }
    bool due = checkpoint_every > 0 && wall() - last_checkpoint_wall_ >= checkpoint_every;
    if (world().distributed()) due = world().broadcast(due ? 1LL : 0LL) != 0;  // rank 0's clock decides
    if (due) write_checkpoint();
  }
  return finish_run(cycles % log_every != 0);
}

}  // namespace cloudfall::core
