// The core's own run-file sections: run, units, output. Mechanisms only, no physics.
#include <limits>

#include "cloudfall_core/config.hpp"

namespace cloudfall::core {

ParamSpec run_spec() {
  ParamSpec s("run", "the time-step loop");
  s.optional<double>("end_time", 1.0, "simulated time at which the run stops").unit("code").min(0.0);
  s.optional<long long>("max_steps", 1000000, "largest number of steps; 0 writes the initial snapshot and stops")
      .min(0);
  s.optional<long long>("seed", 1, "random seed for the initial conditions (each may override it)").min(0);
  s.optional<double>("dt_max", std::numeric_limits<double>::infinity(), "largest time step allowed")
      .unit("code")
      .min_exclusive(0.0)
      .allow_infinity();
  s.optional<double>("dt_min", 0.0, "the run stops with an error if the step falls below this").unit("code").min(0.0);
  s.optional<std::string>("timesteps", "global",
                          "global: every particle on the smallest step; individual: each on the largest power-of-two "
                          "fraction of the cycle (run.dt_max, the snapshot interval, or what is left to the next output) "
                          "below its own limit (docs/timesteps.md)")
      .choices({"global", "individual"});
  s.optional<long long>("max_bins", 30,
                        "individual steps: the most levels of halving below the cycle; a particle that needs a "
                        "shorter step stops the run with an error")
      .range(1, 56);
  s.optional<long long>("timestep_limiter", 4,
                        "individual steps: no particle's step exceeds this factor times a neighbour's, and a particle "
                        "woken by a neighbour on a shorter step joins its new bin at once (Saitoh & Makino 2009); a "
                        "power of two, 0 switches it off")
      .range(0, 1024);
  s.optional<double>("rebalance", 0.1,
                     "several ranks (mpirun): when the busiest rank's compute time exceeds the mean by more than "
                     "this fraction, the particles are cut again along the Morton curve, weighted by each rank's "
                     "measured time per particle (docs/mpi.md §2); 0: never")
      .min(0.0);
  s.optional<long long>("rebalance_every", 20,
                        "several ranks: the steps (with individual steps: the cycles) over which the ranks' compute "
                        "times are measured before each test of run.rebalance")
      .min(1);
  // More threads than the machine has only slows a run down, and a run file is meant to move between
  // machines (a cluster node's file on a laptop): such a value is capped with a warning, not refused.
  // Beyond kMaxThreads it is a typo (libgomp cannot start 100000 threads) and an error.
  s.optional<long long>("threads", 0,
                        "OpenMP threads; 0 uses OMP_NUM_THREADS or all cores; more than the machine's hardware "
                        "threads is capped to them with a warning")
      .min(0)
      .max(static_cast<double>(kMaxThreads));
  s.optional<std::string>("progress", "auto", "progress lines: auto (frequent on a terminal), always, never")
      .choices({"auto", "always", "never"});
  s.optional<double>("progress_interval", 0.0,
                     "seconds of wall time between progress lines; 0 = 2 s on a terminal, 30 s otherwise")
      .unit("s")
      .min(0.0);
  return s;
}

ParamSpec units_spec() {
  ParamSpec s("units", "physical values of the code units (G = M = R = 1, ML91 sec. 9)");
  s.optional<double>("mass", 1.0e4, "mass unit M: the cloud's total mass").unit("Msun").min_exclusive(0.0);
  s.optional<double>("length", 12.6, "length unit R: the cloud's initial radius").unit("pc").min_exclusive(0.0);
  return s;
}

ParamSpec output_spec() {
  ParamSpec s("output", "snapshots and the run log");
  s.optional<std::string>("dir", "out", "output folder (relative to the working directory)");
  s.optional<double>("snapshot_interval", 0.1, "simulated time between snapshots; 0 = first and last only")
      .unit("code")
      .min(0.0);
  s.optional<long long>("log_interval_steps", 1, "steps between rows of stats.csv").min(1);
  s.optional<bool>("overwrite", false, "replace the snapshots of an earlier run in the same folder");
  s.optional<double>("checkpoint_every", 3600.0,
                     "wall-clock time between checkpoints (e.g. 30 min, 2 h); 0 = only at the end of the run and "
                     "on SIGTERM, SIGINT or SIGUSR1")
      .unit("s")
      .min(0.0);
  return s;
}

}  // namespace cloudfall::core
