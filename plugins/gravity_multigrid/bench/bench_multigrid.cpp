// Benchmark of MultigridGravity: time per solve, work in fine sweeps, accuracy, speed-up over direct
// summation, and the cost's scaling with the cell count. Run with OMP_NUM_THREADS set; timings are the
// minimum of a few repetitions.  Usage: bench_multigrid [--quick]
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

#include "../src/multigrid_gravity.hpp"
#include "../tests/test_helpers.hpp"

using namespace cloudfall::mg;
using namespace mgtest;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct Run {
  SolveStats st;
  double t;
  Field f;
};

// One solve from nothing (a new module each repetition, so the warm start has no previous solve).
Run solve(const Particles& p, const Settings& s, int reps) {
  Run r{SolveStats(), 1e30, Field(p.size())};
  for (int k = 0; k < reps; ++k) {
    MultigridGravity g(s);
    const double t0 = now();
    r.st = g.compute(p.size(), p.x.data(), p.y.data(), p.z.data(), p.m.data(), nullptr, 1.0, r.f.ax.data(),
                     r.f.ay.data(), r.f.az.data(), r.f.phi.data());
    r.t = std::min(r.t, now() - t0);
  }
  return r;
}

void line(const char* label, const Run& r) {
  const SolveStats& s = r.st;
  std::printf("%-34s %4dx%4dx%4d %9lld cells  coarse %3d^3  cyc %d+%d  work %5.1f  t %.4f s  "
              "[setup %.3f coarse %.3f fine %.3f forces %.3f]\n",
              label, s.nx, s.ny, s.nz, s.fine_cells, s.coarse_n, s.coarse_cycles, s.fine_cycles, s.work_fine_sweeps, r.t,
              s.t_setup, s.t_coarse, s.t_fine, s.t_forces);
}

double rel(const Field& a, const Field& b, std::size_t i) {
  const double dx = a.ax[i] - b.ax[i], dy = a.ay[i] - b.ay[i], dz = a.az[i] - b.az[i];
  return std::sqrt(dx * dx + dy * dy + dz * dz) / std::sqrt(b.ax[i] * b.ax[i] + b.ay[i] * b.ay[i] + b.az[i] * b.az[i]);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  std::printf("threads: %d\n", omp_get_max_threads());
  const int reps = getenv("REPS") ? atoi(getenv("REPS")) : 3;

  // --- N = 32k, default 80,000-cell budget, against direct summation -------------------------------------
  {
    const Particles p = bcc_sphere(32000, 1.0, 1.0);
    const Run r = solve(p, Settings(), reps);
    line("bcc sphere N=32k, 80k cells", r);
    const double t0 = now();
    const Field d = direct(p, 1.0, 0.0);
    const double td = now() - t0;
    std::vector<double> e;
    for (std::size_t i = 0; i < p.size(); ++i) e.push_back(rel(r.f, d, i));
    const ErrStats s = stats(e);
    std::printf("  direct summation %.3f s: speed-up %.0fx; grid vs direct median %.2e p99 %.2e\n", td, td / r.t,
                s.median, s.p99);
  }
  {
    const double a = 0.2, rt = 0.6;
    const Particles p = quiet_plummer(32000, a, rt, 1.0);
    const Run r = solve(p, Settings(), reps);
    line("quiet Plummer N=32k, 80k cells", r);
    std::vector<double> e;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double rr = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
      if (rr < 1e-9 || rr > 0.9 * rt) continue;
      const double gr = plummer_gr(rr, a, 1.0, 1.0);
      Field an(1);
      const double gx = gr * p.x[i] / rr, gy = gr * p.y[i] / rr, gz = gr * p.z[i] / rr;
      const double dx = r.f.ax[i] - gx, dy = r.f.ay[i] - gy, dz = r.f.az[i] - gz;
      e.push_back(std::sqrt(dx * dx + dy * dy + dz * dz) / std::abs(gr));
    }
    const ErrStats s = stats(e);
    std::printf("  vs analytic (r < 0.9 rt): median %.2e p99 %.2e\n", s.median, s.p99);
  }
  {
    const Particles p = quiet_maclaurin(32000, 1.0, 1.0);
    line("Maclaurin disk N=32k, 80k cells", solve(p, Settings(), reps));
  }

  // --- a sequence of solves, as in a run: the warm start against the paper's cold solves ----------------
  {
    std::printf("sequence of 40 solves (contracting by 0.2%% and moving by up to 0.01 H per axis per solve), "
                "mean per solve:\n");
    const Particles sets[] = {bcc_sphere(32000, 1.0, 1.0), quiet_maclaurin(32000, 1.0, 1.0)};
    const char* names[] = {"bcc sphere N=32k", "Maclaurin disk N=32k"};
    for (int k = 0; k < 2; ++k) {
      Settings paper;  // the stopping rule over whole cycles, the coarse cube to the fine tolerance, no warm start
      paper.warm_start = false;
      paper.last_sweep_change = false;
      paper.coarse_tolerance = paper.tolerance;
      Settings no_warm;  // the default stopping rules without the warm start
      no_warm.warm_start = false;
      Settings kept;  // the warm start on a kept lattice
      kept.regrid = 0.1;
      for (const Settings& s : {paper, no_warm, Settings(), kept}) {
        Particles p = sets[k];
        std::mt19937_64 rng(3);
        std::uniform_real_distribution<double> U(-1.0, 1.0);
        MultigridGravity g(s);
        Field f(p.size());
        double work = 0, fine = 0, coarse = 0, warm = 0, t = 0;
        const int solves = 40;
        for (int n = 0; n < solves; ++n) {
          g.set_time(0.01 * n);  // equal steps, for the warm start's extrapolation
          const double t0 = now();
          const SolveStats st = g.compute(p.size(), p.x.data(), p.y.data(), p.z.data(), p.m.data(), nullptr, 1.0,
                                          f.ax.data(), f.ay.data(), f.az.data(), f.phi.data());
          t += now() - t0;
          work += st.work_fine_sweeps;
          fine += st.fine_cycles;
          coarse += st.coarse_cycles;
          warm += st.warm != 0;
          for (std::size_t i = 0; i < p.size(); ++i) {
            p.x[i] = 0.998 * p.x[i] + 0.01 * st.H * U(rng);
            p.y[i] = 0.998 * p.y[i] + 0.01 * st.H * U(rng);
            p.z[i] = 0.998 * p.z[i] + 0.01 * st.H * U(rng);
          }
        }
        std::printf("  %-22s %-36s cycles %.2f+%.2f  work %5.1f  warm %2.0f%%  t %.4f s\n", names[k],
                    !s.last_sweep_change ? "paper's reading (cycle rule)"
                    : !s.warm_start      ? "sweep rule, coarse 1e-2, no warm"
                    : s.regrid > 0       ? "default + kept lattice (regrid 0.1)"
                                         : "default (+ warm start)",
                    coarse / solves, fine / solves, work / solves, 100.0 * warm / solves, t / solves);
      }
    }
  }

  // --- cost against the cell count at fixed N ------------------------------------------------------------
  {
    const Particles p = random_sphere(32000, 1.0, 1.0, 5);
    std::printf("scaling with the cell budget (random sphere N=32k):\n");
    for (long long b : {80000LL, 160000LL, 320000LL, 640000LL, 1280000LL}) {
      if (quick && b > 320000) break;
      Settings s;
      s.cell_budget = b;
      const Run r = solve(p, s, reps);
      char lab[64];
      std::snprintf(lab, sizeof lab, "  budget %lld", b);
      line(lab, r);
      std::printf("    %.1f ns per fine cell\n", 1e9 * r.t / static_cast<double>(r.st.fine_cells));
    }
  }

  // --- N = 1M, ~1M cells -----------------------------------------------------------------------------
  if (!quick) {
    const Particles p = random_sphere(1000000, 1.0, 1.0, 9);
    Settings s;
    s.cell_budget = 1000000;
    line("random sphere N=1M, 1M cells", solve(p, s, 2));
    const Particles q = quiet_maclaurin(1000000, 1.0, 1.0);
    line("Maclaurin disk N=1M, 1M cells", solve(q, s, 2));
  }
  return 0;
}
