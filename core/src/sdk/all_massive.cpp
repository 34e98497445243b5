#include "cloudfall/all_massive.hpp"

#include <algorithm>
#include <numeric>

#include "cloudfall/comm.hpp"
#include "cloudfall/errors.hpp"

namespace cloudfall {

void AllMassive::gather(const Particles& p, const MassiveParticles& local, const double* len) {
  const Comm& w = world();
  const std::size_t nl = local.n;
  std::vector<std::int64_t> keys;  // (type << 56) | ID, in the order of local
  keys.reserve(nl);
  std::vector<std::uint8_t> own;  // 0: a replicated type's copy, rank 0's entering the gather
  own.reserve(nl);
  for (const ParticleSet* q : p.massive_sets())
    for (std::int64_t id : q->id) {
      keys.push_back(static_cast<std::int64_t>(q->type()) << 56 | id);
      own.push_back(w.owns(q->type()) ? 1 : 0);
    }
  if (keys.size() != nl) throw Error("the massive particles changed since they were listed");
  contributed_.clear();
  std::vector<std::int64_t> own_keys;
  for (std::size_t k = 0; k < nl; ++k)
    if (own[k]) contributed_.push_back(k), own_keys.push_back(keys[k]);
  const std::vector<std::int64_t> all_keys = w.all_gather(own_keys);
  n = all_keys.size();
  std::size_t first = 0;  // this rank's first entry in the concatenation
  const std::vector<std::size_t> counts = w.counts(own_keys.size());
  for (int r = 0; r < w.rank(); ++r) first += counts[static_cast<std::size_t>(r)];
  std::vector<std::size_t> order(n);  // sorted place -> concatenated index
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return all_keys[a] < all_keys[b]; });
  std::vector<std::uint32_t> place(n);
  for (std::size_t q = 0; q < n; ++q) place[order[q]] = static_cast<std::uint32_t>(q);

  order_ = order;
  auto gathered = [&](const double* v, std::vector<double>& out) { out = gather_values(v); };
  gathered(local.x, x);
  gathered(local.y, y);
  gathered(local.z, z);
  gathered(local.m, m);
  if (len) gathered(len, length);
  else length.clear();
  rows.resize(nl);
  std::size_t j = 0;  // this rank's contributed entries, in order
  for (std::size_t k = 0; k < nl; ++k) {
    if (own[k]) {
      rows[k] = place[first + j++];
      continue;
    }
    // A replicated particle: its place is that of rank 0's copy, found by key.
    const auto at = std::lower_bound(order.begin(), order.end(), keys[k],
                                     [&](std::size_t c, std::int64_t key) { return all_keys[c] < key; });
    if (at == order.end() || all_keys[*at] != keys[k])
      throw Error("a replicated particle (type " + std::to_string(keys[k] >> 56) + ", ID " +
                  std::to_string(keys[k] & ((std::int64_t{1} << 56) - 1)) + ") is missing on rank 0");
    rows[k] = static_cast<std::uint32_t>(at - order.begin());
  }
  sorted_rows = rows;
  std::sort(sorted_rows.begin(), sorted_rows.end());
  mask.assign(n, 0);
  for (std::uint32_t r : rows) mask[r] = 1;
}

void AllMassive::active_rows(const std::uint8_t* active, std::vector<std::uint8_t>& mask_out,
                             std::vector<std::uint32_t>& rows_out) const {
  if (!active) {
    mask_out = mask;
    rows_out = sorted_rows;
    return;
  }
  mask_out.assign(n, 0);
  rows_out.clear();
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (active[k]) mask_out[rows[k]] = 1, rows_out.push_back(rows[k]);
  std::sort(rows_out.begin(), rows_out.end());
}

std::vector<double> AllMassive::gather_values(const double* local) const {
  std::vector<double> mine(contributed_.size());
  for (std::size_t j = 0; j < contributed_.size(); ++j) mine[j] = local[contributed_[j]];
  const std::vector<double> cat = world().all_gather(mine);
  std::vector<double> out(n);
  for (std::size_t q = 0; q < n; ++q) out[q] = cat[order_[q]];
  return out;
}

}  // namespace cloudfall
