#include "validation_support.hpp"

#include <sys/wait.h>

#include <cloudfall/testing.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include "cloudfall_core/snapshot.hpp"

namespace validation {

std::string run_config(const std::string& config, const std::string& name, const std::string& extra) {
  const std::string out = std::string(CLOUDFALL_BINARY_DIR) + "/tests/runs/" + name;
  std::filesystem::remove_all(out);
  const std::string cmd = std::string(CLOUDFALL_BINARY_DIR) + "/bin/cloudfall run " + CLOUDFALL_SOURCE_DIR + "/" +
                          config + " --output " + out + " --quiet " + extra + " > " + out + ".stdout 2>&1";
  std::filesystem::create_directories(std::filesystem::path(out).parent_path());
  const int rc = std::system(cmd.c_str());
  // 0: done; 4: stopped at run.max_steps before run.end_time, which is how these tests cut runs short.
  const bool ok = rc != -1 && WIFEXITED(rc) && (WEXITSTATUS(rc) == 0 || WEXITSTATUS(rc) == 4);
  if (!ok) {
    std::ifstream f(out + ".stdout");
    std::stringstream ss;
    ss << f.rdbuf();
    FAIL("cloudfall run failed (" << rc << "): " << cmd << "\n" << ss.str());
  }
  return out;
}

std::map<std::string, std::vector<double>> read_stats(const std::string& dir) {
  REQUIRE(std::ifstream(dir + "/stats.csv").good());
  return cloudfall::testing::read_stats_csv(dir + "/stats.csv");
}

cloudfall::Particles read_particles(const std::string& path, double* time) {
  cloudfall::Particles p;
  auto meta = cloudfall::core::read_snapshot(path, p);
  if (time) *time = meta.time;
  return p;
}

std::vector<double> lagrangian_radii(const cloudfall::Particles& p, const std::vector<double>& fractions) {
  const std::size_t n = p.size();
  double mt = 0, cx = 0, cy = 0, cz = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mt += p.m[i];
    cx += p.m[i] * p.x[i];
    cy += p.m[i] * p.y[i];
    cz += p.m[i] * p.z[i];
  }
  cx /= mt, cy /= mt, cz /= mt;
  std::vector<std::size_t> order(n);
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i)
    r[i] = std::sqrt(std::pow(p.x[i] - cx, 2) + std::pow(p.y[i] - cy, 2) + std::pow(p.z[i] - cz, 2));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return r[a] < r[b]; });
  std::vector<double> out;
  for (double f : fractions) {
    double acc = 0;
    for (std::size_t k = 0; k < n; ++k) {
      acc += p.m[order[k]];
      if (acc >= f * mt) {
        out.push_back(r[order[k]]);
        break;
      }
    }
  }
  return out;
}

double peak_radius(const cloudfall::Particles& p, double w) {
  std::vector<double> m(50, 0.0), mrho(50, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
    const std::size_t b = static_cast<std::size_t>(r / w);
    if (b >= m.size()) continue;
    m[b] += p.m[i];
    mrho[b] += p.m[i] * p.rho[i];
  }
  std::size_t best = 0;
  for (std::size_t b = 0; b < m.size(); ++b)
    if (m[b] > 0 && mrho[b] / m[b] > mrho[best] / std::max(m[best], 1e-300)) best = b;
  return (static_cast<double>(best) + 0.5) * w;
}

std::string snapshot_path(const std::string& dir, int k) {
  char name[32];
  std::snprintf(name, sizeof name, "/snapshot_%04d.h5", k);
  return dir + name;
}

double total_mass(const cloudfall::Particles& p) {
  double m = 0;
  for (cloudfall::ParticleType t : cloudfall::all_particle_types)
    for (double x : p.of(t).m) m += x;
  return m;
}

double max_abs_change(const std::vector<double>& v) {
  double d = 0;
  for (double x : v) d = std::max(d, std::abs(x - v.front()));
  return d;
}

}  // namespace validation
