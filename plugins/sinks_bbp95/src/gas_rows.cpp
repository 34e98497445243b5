#include "gas_rows.hpp"

#include <cloudfall/comm.hpp>

#include <algorithm>
#include <numeric>

namespace cloudfall::sinks {

namespace {
constexpr std::size_t kReals = 16;  // x y z vx vy vz ax ay az m h u phi rho tag active
}

GasRows gather_gas(const Particles& p, const ActiveSet& act, const std::vector<std::size_t>& local,
                   const std::vector<double>& tag) {
  const Comm& w = world();
  std::vector<double> reals;
  std::vector<std::int64_t> ints;  // id, index
  reals.reserve(kReals * local.size());
  ints.reserve(2 * local.size());
  for (std::size_t k = 0; k < local.size(); ++k) {
    const std::size_t i = local[k];
    for (double v : {p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], p.ax[i], p.ay[i], p.az[i], p.m[i], p.h[i],
                     p.u[i], p.phi[i], p.rho[i], tag[k], act.gas_active(i) ? 1.0 : 0.0})
      reals.push_back(v);
    ints.push_back(p.id[i]);
    ints.push_back(static_cast<std::int64_t>(i));
  }
  const std::vector<double> all_reals = w.all_gather(reals);
  const std::vector<std::int64_t> all_ints = w.all_gather(ints);
  const std::vector<std::size_t> counts = w.counts(local.size());
  const std::size_t n = all_ints.size() / 2;
  std::vector<int> owner(n);
  for (std::size_t r = 0, at = 0; r < counts.size(); ++r)
    for (std::size_t k = 0; k < counts[r]; ++k) owner[at++] = static_cast<int>(r);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return all_ints[2 * a] < all_ints[2 * b]; });

  GasRows g;
  std::vector<double>* cols[kReals] = {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.ax, &g.ay,
                                       &g.az, &g.m, &g.h, &g.u, &g.phi, &g.rho, &g.tag, nullptr};
  for (std::vector<double>* c : cols)
    if (c) c->resize(n);
  g.id.resize(n), g.rank.resize(n), g.index.resize(n), g.active.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    const std::size_t s = order[q];
    const double* r = &all_reals[kReals * s];
    for (std::size_t c = 0; c + 1 < kReals; ++c) (*cols[c])[q] = r[c];
    g.active[q] = r[kReals - 1] != 0 ? 1 : 0;
    g.id[q] = all_ints[2 * s];
    g.index[q] = static_cast<std::size_t>(all_ints[2 * s + 1]);
    g.rank[q] = owner[s];
  }
  return g;
}

}  // namespace cloudfall::sinks
