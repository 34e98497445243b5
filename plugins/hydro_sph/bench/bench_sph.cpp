// cf_bench_sph: cost of one full SPH hydro step (density with the global-h update, ideal-gas
// pressure set directly, forces) per particle, on a jittered periodic lattice with ~50 neighbours.
//   cf_bench_sph [threads=2] [max_particles=1000000] [steps=5]
// Prints N, wall ns per particle per step (density / forces / total), CPU ns per particle per
// step divided by the thread count, and bytes per particle (the particle store plus the solver's
// scratch and cell list).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>

#include "solver.hpp"

using namespace cloudfall;

namespace {

void lattice(State& s, int n) {
  Particles& p = s.particles;
  p.resize(static_cast<std::size_t>(n) * n * n);
  const double dx = 1.0 / n;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> U(-1, 1);
  std::size_t k = 0;
  for (int iz = 0; iz < n; ++iz)
    for (int iy = 0; iy < n; ++iy)
      for (int ix = 0; ix < n; ++ix, ++k) {
        p.id[k] = static_cast<std::int64_t>(k);
        p.x[k] = (ix + 0.5 + 0.1 * U(rng)) * dx;
        p.y[k] = (iy + 0.5 + 0.1 * U(rng)) * dx;
        p.z[k] = (iz + 0.5 + 0.1 * U(rng)) * dx;
        p.vx[k] = 0.1 * U(rng);
        p.vy[k] = 0.1 * U(rng);
        p.vz[k] = 0.1 * U(rng);
        p.m[k] = dx * dx * dx;
        p.u[k] = 1.0 + 0.1 * U(rng);
      }
  for (int d = 0; d < 3; ++d) {
    p.domain.periodic[d] = true;
    p.domain.hi[d] = 1.0;
  }
}

std::size_t store_bytes(const Particles& p) {
  std::size_t b = p.id.capacity() * sizeof(std::int64_t);
  for (const auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.ax, &p.ay, &p.az, &p.m, &p.h, &p.rho, &p.u,
                        &p.dudt, &p.P, &p.cs, &p.T, &p.phi})
    b += v->capacity() * sizeof(double);
  return b;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU time of the whole process (all threads): on a machine shared with other jobs, CPU time /
// threads estimates the wall time the step would take with the cores to itself.
double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  const double max_n = argc > 2 ? std::atof(argv[2]) : 1e6;
  const int steps = argc > 3 ? std::atoi(argv[3]) : 5;
  omp_set_num_threads(threads);
  std::printf("threads %d, %d steps each, global h, 50 neighbours, conduction on\n", threads, steps);
  std::printf("%10s %8s %11s %11s %11s %14s %8s\n", "N", "ngb_med", "wall dens", "wall force", "wall step",
              "cpu/thr step", "bytes/p");
  for (int side : {22, 46, 100}) {
    const double n = std::pow(side, 3);
    if (n > max_n * 1.01) break;
    State s;
    lattice(s, side);
    Particles& p = s.particles;
    sph::Settings set;
    sph::Solver solver(set);
    double t_density = 0, t_forces = 0, t_cpu = 0;
    for (int step = -1; step < steps; ++step) {  // step -1: warm-up (first h search)
      for (std::size_t i = 0; i < p.size(); ++i) p.ax[i] = p.ay[i] = p.az[i] = p.dudt[i] = 0;
      const double c0 = cpu_seconds();
      auto t0 = std::chrono::steady_clock::now();
      solver.density(s);
      const double td = seconds_since(t0);
      t0 = std::chrono::steady_clock::now();
      const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for
      for (std::ptrdiff_t i = 0; i < sn; ++i) {  // ideal gas, gamma = 5/3, set directly
        p.P[i] = (2.0 / 3.0) * p.rho[i] * p.u[i];
        p.cs[i] = std::sqrt(10.0 / 9.0 * p.u[i]);
      }
      solver.forces(s);
      const double tf = seconds_since(t0);
      const double tc = cpu_seconds() - c0;
      if (step >= 0) {
        t_density += td;
        t_forces += tf;
        t_cpu += tc;
      }
    }
    const double per = 1e9 / (n * steps);
    std::printf("%10.0f %8.0f %11.0f %11.0f %11.0f %14.0f %8.0f\n", n, solver.report().neighbours_median,
                t_density * per, t_forces * per, (t_density + t_forces) * per, t_cpu * per / threads,
                static_cast<double>(store_bytes(p) + solver.bytes()) / n);
    std::fflush(stdout);
  }
  return 0;
}
