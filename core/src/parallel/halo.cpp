// GasHalo (halo.hpp) over MPI_Alltoallv.
#include "cloudfall/halo.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "cloudfall/comm.hpp"
#include "cloudfall/errors.hpp"
#include "mpi_session.hpp"

namespace cloudfall {

namespace {
std::vector<int> displacements(const std::vector<int>& counts, int scale) {
  std::vector<int> d(counts.size(), 0);
  for (std::size_t r = 1; r < counts.size(); ++r) d[r] = d[r - 1] + counts[r - 1] * scale;
  return d;
}
std::vector<int> scaled(const std::vector<int>& counts, int scale) {
  std::vector<int> s(counts);
  for (int& c : s) c *= scale;
  return s;
}
}  // namespace

namespace {

// The occupancy grid of the halo search: kGrid^3 cells over the box of every rank's gas.
constexpr int kGrid = 32;
constexpr std::size_t kCells = static_cast<std::size_t>(kGrid) * kGrid * kGrid;

struct Grid {
  double lo[3] = {0, 0, 0};
  double width[3] = {1, 1, 1};
  std::size_t cell(double x, double y, double z) const {
    const double c[3] = {x, y, z};
    std::size_t k[3];
    for (int a = 0; a < 3; ++a) {
      const double f = (c[a] - lo[a]) / width[a];
      k[a] = f <= 0 ? 0 : f >= kGrid - 1 ? kGrid - 1 : static_cast<std::size_t>(f);
    }
    return (k[2] * kGrid + k[1]) * kGrid + k[0];
  }
};

// Grows the occupied cells of `occ` by d[a] cells along each axis a (a box: it holds every cell
// within the distance that d covers), one axis at a time, each line by a running count.
void dilate(std::vector<std::uint8_t>& occ, const int d[3]) {
  std::vector<std::uint8_t> out(kCells);
  int prefix[kGrid + 1];
  for (int a = 0; a < 3; ++a) {
    if (d[a] <= 0) continue;
    const std::size_t stride = a == 0 ? 1 : a == 1 ? kGrid : static_cast<std::size_t>(kGrid) * kGrid;
    for (std::size_t c0 = 0; c0 < kCells; ++c0) {
      if ((c0 / stride) % kGrid != 0) continue;  // c0: the first cell of a line along a
      prefix[0] = 0;
      for (int k = 0; k < kGrid; ++k) prefix[k + 1] = prefix[k] + occ[c0 + static_cast<std::size_t>(k) * stride];
      for (int k = 0; k < kGrid; ++k) {
        const int lo = std::max(0, k - d[a]), hi = std::min(kGrid - 1, k + d[a]);
        out[c0 + static_cast<std::size_t>(k) * stride] = prefix[hi + 1] - prefix[lo] > 0 ? 1 : 0;
      }
    }
    occ.swap(out);
  }
}

}  // namespace

// The halo of this rank's gas: each rank marks the cells of a 32^3 grid (over every rank's gas)
// that hold its gas, the marks are gathered, and a rank sends to rank r its particles in r's cells
// grown by the radius (rounded up to whole cells: a superset of the particles within the radius of
// any of r's, never fewer).
void GasHalo::find(const Particles& p, double radius) {
  const Comm& w = world();
  radius_ = radius;
  received_ = 0;
  send_index_.clear();
  if (!w.distributed()) return;
  const CommTimer timer;  // (the selection too: it is the halo's cost)
  for (int a = 0; a < 3; ++a)
    if (p.domain.periodic[a]) throw Error("the halo of a periodic box is not supported on several ranks yet");
  const std::size_t n = p.size();
  const double inf = std::numeric_limits<double>::infinity();
  Grid g;
  const std::vector<double>* c[3] = {&p.x, &p.y, &p.z};
  int d[3] = {0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    double lo = inf, hi = -inf;
    for (double v : *c[a]) lo = std::min(lo, v), hi = std::max(hi, v);
    lo = w.min(lo);
    hi = w.max(hi);
    if (!(lo <= hi)) lo = hi = 0;  // no gas anywhere
    g.lo[a] = lo;
    g.width[a] = hi > lo ? (hi - lo) / kGrid : 1.0;
    const double cells = std::ceil(radius / g.width[a]);  // (a flat axis: every cell)
    d[a] = cells < kGrid ? static_cast<int>(cells) : kGrid;
  }
  std::vector<std::uint8_t> mine(kCells, 0);
  std::vector<std::size_t> cell(n);
  for (std::size_t i = 0; i < n; ++i) mine[cell[i] = g.cell(p.x[i], p.y[i], p.z[i])] = 1;
  std::vector<double> packed(kCells / 64, 0.0);  // 64 cells a word, gathered as doubles' bits
  for (std::size_t k = 0; k < kCells; ++k)
    if (mine[k]) {
      std::uint64_t bits;
      std::memcpy(&bits, &packed[k / 64], 8);
      bits |= std::uint64_t{1} << (k % 64);
      std::memcpy(&packed[k / 64], &bits, 8);
    }
  const std::vector<double> all = w.all_gather(packed);
  const int ranks = w.size();
  send_counts_.assign(static_cast<std::size_t>(ranks), 0);
  std::vector<std::uint8_t> near(kCells);
  for (int r = 0; r < ranks; ++r) {
    if (r == w.rank()) continue;
    bool any = false;
    for (std::size_t k = 0; k < kCells; ++k) {
      std::uint64_t bits;
      std::memcpy(&bits, &all[static_cast<std::size_t>(r) * (kCells / 64) + k / 64], 8);
      near[k] = static_cast<std::uint8_t>((bits >> (k % 64)) & 1);
      any = any || near[k];
    }
    if (!any) continue;  // a rank without gas
    dilate(near, d);
    for (std::size_t i = 0; i < n; ++i)
      if (near[cell[i]]) {
        send_index_.push_back(static_cast<std::uint32_t>(i));
        ++send_counts_[static_cast<std::size_t>(r)];
      }
  }
  recv_counts_.assign(static_cast<std::size_t>(ranks), 0);
  MPI_Alltoall(send_counts_.data(), 1, MPI_INT, recv_counts_.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (int cnt : recv_counts_) received_ += static_cast<std::size_t>(cnt);
}

void GasHalo::fetch(const double* local, double* halo, int components) const {
  if (!world().distributed()) return;
  const CommTimer timer;
  const auto nc = static_cast<std::size_t>(components);
  std::vector<double> send(send_index_.size() * nc);
  for (std::size_t k = 0; k < send_index_.size(); ++k)
    for (std::size_t c = 0; c < nc; ++c) send[k * nc + c] = local[send_index_[k] * nc + c];
  const std::vector<int> sc = scaled(send_counts_, components), rc = scaled(recv_counts_, components);
  const std::vector<int> sd = displacements(send_counts_, components), rd = displacements(recv_counts_, components);
  double dummy = 0;
  MPI_Alltoallv(send.empty() ? &dummy : send.data(), sc.data(), sd.data(), MPI_DOUBLE, received_ ? halo : &dummy,
                rc.data(), rd.data(), MPI_DOUBLE, MPI_COMM_WORLD);
}

void GasHalo::return_max(const double* halo, double* local) const {
  if (!world().distributed()) return;
  const CommTimer timer;
  std::vector<double> back(send_index_.size());
  const std::vector<int> sd = displacements(send_counts_, 1), rd = displacements(recv_counts_, 1);
  double dummy = 0;
  // The reverse of fetch: what this rank received goes back to its owners.
  MPI_Alltoallv(received_ ? halo : &dummy, recv_counts_.data(), rd.data(), MPI_DOUBLE, back.empty() ? &dummy : back.data(),
                send_counts_.data(), sd.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  for (std::size_t k = 0; k < send_index_.size(); ++k) {
    double& v = local[send_index_[k]];
    v = std::max(v, back[k]);
  }
}

void GasHalo::fetch(const std::int64_t* local, std::int64_t* halo) const {
  if (!world().distributed()) return;
  const CommTimer timer;
  std::vector<std::int64_t> send(send_index_.size());
  for (std::size_t k = 0; k < send_index_.size(); ++k) send[k] = local[send_index_[k]];
  const std::vector<int> sd = displacements(send_counts_, 1), rd = displacements(recv_counts_, 1);
  std::int64_t dummy = 0;
  MPI_Alltoallv(send.empty() ? &dummy : send.data(), send_counts_.data(), sd.data(), MPI_INT64_T,
                received_ ? halo : &dummy, recv_counts_.data(), rd.data(), MPI_INT64_T, MPI_COMM_WORLD);
}

}  // namespace cloudfall
