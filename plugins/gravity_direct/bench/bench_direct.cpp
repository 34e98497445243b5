// cf_bench_direct [repetitions]: wall time of one direct-sum force + potential evaluation at N = 4k, 16k,
// 32k on all OpenMP threads, printed as a Markdown table of pair interactions per second (N² per
// evaluation: the loop computes every pair, the particle's own included). Uniform random sphere; the
// median of `repetitions` (default 3) runs. The machine may be shared: the table also gives pairs per
// CPU-second of this process (getrusage), which a loaded machine disturbs far less, and the load average.
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "../src/direct_sum.hpp"

namespace dg = cloudfall::direct_gravity;

namespace {

double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Timing {
  double wall, cpu;  // medians over the repetitions [s]
};

Timing time_one(std::size_t n, dg::SofteningMode mode, int reps) {
  std::mt19937_64 gen(42);
  std::vector<double> x(n), y(n), z(n), m(n, 1.0 / n), eps(n), gx(n), gy(n), gz(n), phi(n);
  for (std::size_t i = 0; i < n; ++i) {
    double px, py, pz;
    do {
      px = 2 * uniform01(gen) - 1, py = 2 * uniform01(gen) - 1, pz = 2 * uniform01(gen) - 1;
    } while (px * px + py * py + pz * pz > 1);
    x[i] = px, y[i] = py, z[i] = pz, eps[i] = 0.02 + 0.03 * uniform01(gen);
  }
  dg::DirectSumInput in{x.data(), y.data(), z.data(), m.data(), eps.data(), n, mode, 0.03, 1.0};
  std::vector<double> wall, cpu;
  for (int r = 0; r < reps; ++r) {
    const double c0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    dg::direct_sum(in, gx.data(), gy.data(), gz.data(), phi.data());
    const auto t1 = std::chrono::steady_clock::now();
    cpu.push_back(cpu_seconds() - c0);
    wall.push_back(std::chrono::duration<double>(t1 - t0).count());
  }
  return {median(wall), median(cpu)};
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const int threads = omp_get_max_threads();
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) < 1) load[0] = -1;
  std::printf("Direct-sum softened gravity (`direct`), one evaluation of forces and potentials; median of %d runs, "
              "%d OpenMP threads, load average %.2f at the start.\n\n",
              reps, threads, load[0]);
  std::printf("| N | softening | wall [s] | pairs/s | pairs per CPU-second (one core) |\n");
  std::printf("|---:|---|---:|---:|---:|\n");
  for (std::size_t n : {4096u, 16384u, 32768u}) {
    for (auto mode : {dg::SofteningMode::Fixed, dg::SofteningMode::SmoothingLength}) {
      const Timing t = time_one(n, mode, reps);
      const double pairs = static_cast<double>(n) * static_cast<double>(n);
      std::printf("| %zu | %s | %.4f | %.3e | %.3e |\n", n,
                  mode == dg::SofteningMode::Fixed ? "fixed" : "smoothing_length", t.wall, pairs / t.wall,
                  pairs / t.cpu);
    }
  }
  std::printf("\npairs/s = N²/wall. On an idle machine with every thread on its own core, pairs/s ≈ threads × "
              "(pairs per CPU-second).\n");
  return 0;
}
