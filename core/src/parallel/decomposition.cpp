#include "decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "../sdk/morton.hpp"

namespace cloudfall::core {

namespace {

std::uint64_t cell(double c, double lo, double side) {
  constexpr double cells = 2097152.0;  // 2^21
  const double f = (c - lo) / side * cells;
  if (!(f > 0)) return 0;
  if (f >= cells - 1) return 2097151;
  return static_cast<std::uint64_t>(f);
}

struct Entry {
  std::uint64_t key;
  int type;
  std::int64_t id;
  std::size_t index;
};

}  // namespace

std::uint64_t morton_key(double x, double y, double z, const double lo[3], double side) {
  return morton_spread3(cell(x, lo[0], side)) << 2 | morton_spread3(cell(y, lo[1], side)) << 1 | morton_spread3(cell(z, lo[2], side));
}

CurveBox curve_box(const Particles& p, const Comm* over) {
  const double inf = std::numeric_limits<double>::infinity();
  CurveBox b;
  double hi[3] = {-inf, -inf, -inf};
  for (int d = 0; d < 3; ++d) b.lo[d] = inf;
  for (ParticleType t : all_particle_types) {
    if (Comm::replicated(t)) continue;
    const ParticleSet& q = p.of(t);
    const std::vector<double>* c[3] = {&q.x, &q.y, &q.z};
    for (int d = 0; d < 3; ++d)
      for (double v : *c[d])
        if (std::isfinite(v)) b.lo[d] = std::min(b.lo[d], v), hi[d] = std::max(hi[d], v);
  }
  b.side = 0;
  for (int d = 0; d < 3; ++d) {
    if (over) b.lo[d] = over->min(b.lo[d]), hi[d] = over->max(hi[d]);
    b.side = std::max(b.side, hi[d] - b.lo[d]);
  }
  if (!(b.side > 0)) b.side = 1;
  b.side *= 1 + 1e-9;
  for (int d = 0; d < 3; ++d)
    if (!std::isfinite(b.lo[d])) b.lo[d] = 0;
  return b;
}

std::size_t keep_rank_share(Particles& p, const Comm& comm) {
  const int ranks = comm.size();
  if (ranks <= 1) return p.total_size();
  const CurveBox box = curve_box(p, nullptr);
  const double* lo = box.lo;
  const double side = box.side;

  std::vector<Entry> all;
  all.reserve(p.total_size());
  for (ParticleType t : all_particle_types) {
    const ParticleSet& q = p.of(t);
    if (Comm::replicated(t)) continue;  // every rank keeps them all
    for (std::size_t i = 0; i < q.size(); ++i)
      all.push_back({morton_key(q.x[i], q.y[i], q.z[i], lo, side), static_cast<int>(t), q.id[i], i});
  }
  std::sort(all.begin(), all.end(), [](const Entry& a, const Entry& b) {
    return std::tie(a.key, a.type, a.id) < std::tie(b.key, b.type, b.id);
  });
  const std::size_t n = all.size();
  const auto r = static_cast<std::size_t>(comm.rank());
  const std::size_t begin = n * r / static_cast<std::size_t>(ranks);
  const std::size_t end = n * (r + 1) / static_cast<std::size_t>(ranks);
  std::vector<std::vector<std::size_t>> kept(particle_type_count);
  for (std::size_t k = begin; k < end; ++k) kept[static_cast<std::size_t>(all[k].type)].push_back(all[k].index);
  std::size_t replicated = 0;
  for (ParticleType t : all_particle_types) {
    if (Comm::replicated(t)) {
      replicated += p.of(t).size();
      continue;
    }
    auto& v = kept[static_cast<std::size_t>(t)];
    std::sort(v.begin(), v.end());
    p.of(t).keep(v);
  }
  return end - begin + replicated;
}

}  // namespace cloudfall::core
