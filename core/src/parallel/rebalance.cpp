#include "rebalance.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include "../run/checkpoint.hpp"
#include "../run/core_driver.hpp"
#include "../run/particle_copy.hpp"
#include "cloudfall/comm.hpp"
#include "cloudfall/errors.hpp"
#include "decomposition.hpp"
#include "mpi_session.hpp"

namespace cloudfall::core {

namespace {

// Every double of one particle of a set, in one order (the fixed fields, the gas's, the registered).
struct RowLayout {
  explicit RowLayout(const ParticleSet& q) : gas(q.type() == ParticleType::Gas) {
    width = std::size(kSetFields) + (gas ? std::size(kGasFields) : 0);
    for (const auto& f : q.extra_fields()) width += static_cast<std::size_t>(f.components);
  }
  void pack(const ParticleSet& q, std::size_t i, double* out) const {
    for (SetField f : kSetFields) *out++ = (q.*f)[i];
    if (gas)
      for (GasField f : kGasFields) *out++ = (static_cast<const Particles&>(q).*f)[i];
    for (const auto& f : q.extra_fields()) {
      const auto c = static_cast<std::size_t>(f.components);
      const double* d = q.field(f.name) + c * i;
      out = std::copy(d, d + c, out);
    }
  }
  void unpack(ParticleSet& q, std::size_t i, const double* in) const {
    for (SetField f : kSetFields) (q.*f)[i] = *in++;
    if (gas)
      for (GasField f : kGasFields) (static_cast<Particles&>(q).*f)[i] = *in++;
    for (const auto& f : q.extra_fields()) {
      const auto c = static_cast<std::size_t>(f.components);
      std::copy(in, in + c, q.field(f.name) + c * i);
      in += c;
    }
  }
  bool gas;
  std::size_t width = 0;
};

template <class T>
std::vector<T> all_to_all(const std::vector<std::vector<T>>& out, MPI_Datatype type) {
  const int ranks = world().size();
  std::vector<int> send(static_cast<std::size_t>(ranks)), recv(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) send[static_cast<std::size_t>(r)] = static_cast<int>(out[static_cast<std::size_t>(r)].size());
  MPI_Alltoall(send.data(), 1, MPI_INT, recv.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::vector<int> sd(static_cast<std::size_t>(ranks), 0), rd(static_cast<std::size_t>(ranks), 0);
  for (std::size_t r = 1; r < sd.size(); ++r) sd[r] = sd[r - 1] + send[r - 1], rd[r] = rd[r - 1] + recv[r - 1];
  std::vector<T> flat(static_cast<std::size_t>(sd.back() + send.back()));
  for (std::size_t r = 0; r < out.size(); ++r) std::copy(out[r].begin(), out[r].end(), flat.begin() + sd[r]);
  std::vector<T> in(static_cast<std::size_t>(rd.back() + recv.back()));
  MPI_Alltoallv(flat.data(), send.data(), sd.data(), type, in.data(), recv.data(), rd.data(), type, MPI_COMM_WORLD);
  return in;
}

}  // namespace

void migrate_particles(Particles& p, const std::vector<int>& owner) {
  const Comm& w = world();
  const CommTimer timer;
  const auto ranks = static_cast<std::size_t>(w.size());
  std::size_t at = 0;  // into owner
  for (ParticleType t : all_particle_types) {
    if (Comm::replicated(t)) continue;
    ParticleSet& q = p.of(t);
    const RowLayout row(q);
    std::vector<std::vector<double>> reals(ranks);
    std::vector<std::vector<std::int64_t>> ids(ranks);
    std::vector<std::size_t> kept;
    std::vector<double> buf(row.width);
    for (std::size_t i = 0; i < q.size(); ++i) {
      const int r = owner.at(at++);
      if (r == w.rank()) {
        kept.push_back(i);
        continue;
      }
      row.pack(q, i, buf.data());
      auto& dst = reals[static_cast<std::size_t>(r)];
      dst.insert(dst.end(), buf.begin(), buf.end());
      ids[static_cast<std::size_t>(r)].push_back(q.id[i]);
    }
    const std::vector<double> in = all_to_all(reals, MPI_DOUBLE);
    const std::vector<std::int64_t> in_ids = all_to_all(ids, MPI_INT64_T);
    if (in.size() != in_ids.size() * row.width)
      throw Error("rebalance: the ranks' particles of type " + std::string(particle_type_name(t)) +
                  " have different fields");
    q.keep(kept);
    const std::size_t n0 = q.size();
    q.resize(n0 + in_ids.size());
    for (std::size_t k = 0; k < in_ids.size(); ++k) {
      q.id[n0 + k] = in_ids[k];
      row.unpack(q, n0 + k, in.data() + k * row.width);
    }
    q.sort_by_id();  // the order every sum of a one-rank run follows (docs/mpi.md §5)
  }
  if (at != owner.size()) throw Error("rebalance: " + std::to_string(owner.size()) + " owners for " + std::to_string(at) + " particles");
}

std::vector<int> weighted_owners(const Particles& p, double weight) {
  const Comm& w = world();
  const CurveBox box = curve_box(p, &w);
  std::vector<std::int64_t> keys, ties;
  for (ParticleType t : all_particle_types) {
    if (Comm::replicated(t)) continue;
    const ParticleSet& q = p.of(t);
    for (std::size_t i = 0; i < q.size(); ++i) {
      keys.push_back(static_cast<std::int64_t>(morton_key(q.x[i], q.y[i], q.z[i], box.lo, box.side)));
      ties.push_back(static_cast<std::int64_t>(t) << 56 | q.id[i]);
    }
  }
  const std::size_t mine = keys.size();
  const std::vector<std::int64_t> all_keys = w.all_gather(keys), all_ties = w.all_gather(ties);
  const std::vector<double> weights = w.all_gather(std::vector<double>{weight});
  const std::vector<std::size_t> counts = w.counts(mine);
  const std::size_t n = all_keys.size();
  std::vector<double> wt(n);
  std::size_t first = 0;
  for (std::size_t r = 0, k = 0; r < counts.size(); ++r) {
    if (static_cast<int>(r) == w.rank()) first = k;
    for (std::size_t j = 0; j < counts[r]; ++j) wt[k++] = weights[r];
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return all_keys[a] != all_keys[b] ? all_keys[a] < all_keys[b] : all_ties[a] < all_ties[b];
  });
  double total = 0;
  for (std::size_t q : order) total += wt[q];
  const int ranks = w.size();
  std::vector<int> owner_of(n);
  std::vector<std::size_t> got(static_cast<std::size_t>(ranks), 0);
  double before = 0;
  for (std::size_t q : order) {  // each piece ends where the cumulative weight reaches its share
    const int r = std::min(ranks - 1, static_cast<int>(std::floor(ranks * (before + 0.5 * wt[q]) / total)));
    owner_of[q] = r;
    ++got[static_cast<std::size_t>(r)];
    before += wt[q];
  }
  for (std::size_t c : got)
    if (c < 2) return {};  // a rank would be left without particles of its own: keep the present cut
  return std::vector<int>(owner_of.begin() + static_cast<std::ptrdiff_t>(first),
                          owner_of.begin() + static_cast<std::ptrdiff_t>(first + mine));
}

void Rebalancer::restart_clock() {
  t0_ = std::chrono::steady_clock::now();
  comm0_ = world().seconds();
}

bool Rebalancer::after_step(State& s, ModuleSet& ms, Log& log) {
  const Comm& w = world();
  if (!w.distributed() || !(threshold_ > 0) || ++steps_ < every_) return false;
  steps_ = 0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  const double busy = std::max(wall - (w.seconds() - comm0_), 1e-9);
  const std::vector<double> all = w.all_gather(std::vector<double>{busy});
  double mean = 0, most = 0;
  for (double b : all) mean += b / static_cast<double>(all.size()), most = std::max(most, b);
  imbalance_ = most / mean - 1;
  if (imbalance_ <= threshold_) {
    restart_clock();
    return false;
  }
  auto own_count = [&] {  // this rank's particles of the types that are cut
    std::size_t k = 0;
    for (ParticleType t : all_particle_types)
      if (!Comm::replicated(t)) k += s.particles.of(t).size();
    return k;
  };
  const std::size_t mine = own_count();
  const std::vector<int> owners = weighted_owners(s.particles, busy / static_cast<double>(std::max<std::size_t>(mine, 1)));
  if (owners.empty()) {
    restart_clock();
    return false;
  }
  // The modules' states, their per-particle records as fields that travel (checkpoint.hpp).
  Checkpoint c;
  c.modules = save_module_states(ms, s);
  Particles copy;
  if (move_entries_to_fields(c, copy, s.particles)) {
    migrate_particles(copy, owners);
    take_particle_entries(c, copy, "rebalance");
    adopt_particles(copy, s.particles, "rebalance");
  } else {
    migrate_particles(s.particles, owners);
  }
  for (std::size_t i = 0; i < ms.modules.size(); ++i) {
    const LoadedModule& lm = ms.modules[i];
    stage(lm.name(), "restore_state", s, [&] { lm.get()->restore_state(c.modules[i].state); });
  }
  const std::size_t now = own_count();
  const long long most_now = w.max(static_cast<long long>(now));
  char b[64];
  std::snprintf(b, sizeof b, "%.1f%%", 100 * imbalance_);
  log.info("rebalance at step " + std::to_string(s.step()) + ": the busiest rank computed " + b +
           " longer than the mean over the last " + std::to_string(every_) + " steps; rank 0 now holds " +
           std::to_string(now) + " particles, the largest share " + std::to_string(most_now));
  restart_clock();
  return true;
}

}  // namespace cloudfall::core
