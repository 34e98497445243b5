#include "distributed_sph.hpp"

#include <cloudfall/comm.hpp>
#include <cloudfall/errors.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace cloudfall::sph {


// The global sample: the IDs at positions s N / S of every rank's IDs in ascending order (the
// one-rank run's sample when its gas is in ID order). Made again whenever a rank's gas changed.
void DistributedSph::update_sample(const Particles& p) {
  const bool same = p.id == sampled_local_ids_;
  if (world().max(same ? 0LL : 1LL) != 0) {
    std::vector<std::int64_t> all = world().all_gather(p.id);
    std::sort(all.begin(), all.end());
    const std::size_t n = all.size(), samples = std::min(n, kMedianSample);
    sample_ids_.resize(samples);
    for (std::size_t s = 0; s < samples; ++s) sample_ids_[s] = all[s * n / samples];
    std::sort(sample_ids_.begin(), sample_ids_.end());
    sampled_local_ids_ = p.id;
  }
  sample_.points.clear();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::binary_search(sample_ids_.begin(), sample_ids_.end(), p.id[i]))
      sample_.points.push_back(ext_of_local_[i]);
  sample_.median = [](std::vector<double>& mine) {
    std::vector<double> all = world().all_gather(mine);
    auto mid = all.begin() + static_cast<std::ptrdiff_t>(all.size() / 2);
    std::nth_element(all.begin(), mid, all.end());
    return *mid;
  };
}

void DistributedSph::build_extended(const State& s, double radius) {
  const Particles& p = s.particles;
  halo_.find(p, radius);
  const std::size_t n = p.size(), nh = halo_.size(), ne = n + nh;
  std::vector<std::int64_t> halo_id(nh);
  halo_.fetch(p.id.data(), halo_id.data());
  std::vector<double> own(5 * n), got(5 * nh);
  for (std::size_t i = 0; i < n; ++i) {
    const double v[5] = {p.x[i], p.y[i], p.z[i], p.m[i], p.h[i]};
    std::copy(v, v + 5, own.begin() + static_cast<std::ptrdiff_t>(5 * i));
  }
  halo_.fetch(own.data(), got.data(), 5);

  // The extended set in ID order: entry e is local (key < n) or halo particle key - n.
  std::vector<std::size_t> key(ne);
  std::iota(key.begin(), key.end(), std::size_t{0});
  auto id_of = [&](std::size_t k) { return k < n ? p.id[k] : halo_id[k - n]; };
  std::sort(key.begin(), key.end(), [&](std::size_t a, std::size_t b) { return id_of(a) < id_of(b); });
  Particles& e = ext_.particles;
  e.domain = p.domain;
  e.resize(ne);
  ext_of_local_.resize(n);
  ext_of_halo_.resize(nh);
  for (std::size_t q = 0; q < ne; ++q) {
    const std::size_t k = key[q];
    e.id[q] = id_of(k);
    const double* v = k < n ? own.data() + 5 * k : got.data() + 5 * (k - n);
    e.x[q] = v[0], e.y[q] = v[1], e.z[q] = v[2], e.m[q] = v[3], e.h[q] = v[4];
    if (k < n) {
      ext_of_local_[k] = static_cast<std::uint32_t>(q);
      e.rho[q] = p.rho[k];
    } else {
      ext_of_halo_[k - n] = static_cast<std::uint32_t>(q);
      e.rho[q] = 0;
    }
  }
  ext_.units = s.units;
  ext_.log = s.log;
  set_active(s.active());
}

// This rank's particles that the core made active (all of them with global steps), in the
// extended set; with individual steps their bins, and the extended set's wake-ups.
void DistributedSph::set_active(const ActiveSet& core) {
  const std::size_t ne = ext_.particles.size();
  active_mask_.assign(ne, 0);
  for (std::size_t i = 0; i < ext_of_local_.size(); ++i)
    if (core.gas_active(i)) active_mask_[ext_of_local_[i]] = 1;
  active_index_.clear();
  for (std::size_t q = 0; q < ne; ++q)
    if (active_mask_[q]) active_index_.push_back(static_cast<std::uint32_t>(q));
  active_ = ActiveSet{};
  active_.everyone = false;
  active_.individual = core.individual;
  ActiveSet::Type& g = active_.type[0];
  g.index = active_index_.data();
  g.count = active_index_.size();
  g.mask = active_mask_.data();
  if (core.individual) {
    const std::int8_t* bin = core.of(ParticleType::Gas).bin;
    bin_ext_.assign(ne, 0);
    if (bin)
      for (std::size_t i = 0; i < ext_of_local_.size(); ++i) bin_ext_[ext_of_local_[i]] = bin[i];
    g.bin = bin_ext_.data();
    active_.limiter_levels = core.limiter_levels;
    if (core.wake) {
      wake_ext_.assign(ne, INT8_MIN);
      active_.wake = wake_ext_.data();
    }
  }
}

void DistributedSph::particles_removed(const std::vector<std::size_t>& kept) {
  for (std::vector<double>* v : {&omega_local_, &count_local_, &mu_local_, &rho_last_, &h_last_, &t_last_, &drho_dt_})
    if (!v->empty()) keep_entries(*v, kept, v == &omega_local_ ? 1.0 : 0.0);
  solver_.restore_carried(solver_.global_h(), mu_local_);  // dt_limits reads it before the next forces
}

void DistributedSph::density(State& s) {
  Particles& p = s.particles;
  const Settings& set = solver_.settings();
  const bool adaptive = set.smoothing == Smoothing::Adaptive;
  // Individual time steps: the inactive particles' rho and h predicted to now before anything is
  // fetched (the halo then holds them predicted), as the one-rank solver predicts its own.
  const ActiveSet& core = s.active();
  individual_ = core.individual;
  const bool subset = !core.all();
  solver_.set_external_prediction(individual_);
  if (individual_ && subset) solver_.predict_density(p, core.of(ParticleType::Gas).mask, s.time(), prediction_of());
  const std::size_t n = p.size();
  if (individual_ && omega_local_.size() != n) omega_local_.assign(n, 1.0), count_local_.assign(n, 0.0);
  // The whole gas's box and count: the cell grid of a one-rank run (neighbours.hpp CellGrid).
  const double inf = std::numeric_limits<double>::infinity();
  double lo[3] = {inf, inf, inf}, hi[3] = {-inf, -inf, -inf};
  const std::vector<double>* c[3] = {&p.x, &p.y, &p.z};
  for (int a = 0; a < 3; ++a)
    for (double v : *c[a]) lo[a] = std::min(lo[a], v), hi[a] = std::max(hi[a], v);
  const auto total = static_cast<std::size_t>(world().sum(static_cast<long long>(p.size())));
  for (int a = 0; a < 3; ++a) {
    grid_.lo[a] = world().min(lo[a]);
    grid_.hi[a] = world().max(hi[a]);
  }
  grid_.points = total;
  // The h the halo must reach: the global h, or (adaptive) the largest h_i of any rank's gas.
  double h_local_max = 0;
  bool all_known = true;
  for (double v : p.h) {
    h_local_max = std::max(h_local_max, v);
    all_known = all_known && v > 0 && std::isfinite(v);
  }
  // Adaptive: a rank whose guesses are not all known makes every rank start from the global h, so
  // that the solver takes the same (collective) path everywhere.
  const bool known = !adaptive || world().min(all_known ? 1.0 : 0.0) > 0;
  double h = adaptive ? (known ? world().max(h_local_max) : 0.0) : solver_.global_h();
  if (!(h > 0)) {  // the one-rank run's first h: the h of its first particle (the lowest ID), or the estimate
    std::vector<double> first = {inf, 0.0};
    if (!p.empty()) {
      const auto k = static_cast<std::size_t>(std::min_element(p.id.begin(), p.id.end()) - p.id.begin());
      first = {static_cast<double>(p.id[k]), p.h[k]};
    }
    const std::vector<double> all = world().all_gather(first);
    double id0 = inf, h0 = 0;
    for (std::size_t r = 0; r + 1 < all.size(); r += 2)
      if (all[r] < id0) id0 = all[r], h0 = all[r + 1];
    if (h0 > 0 && std::isfinite(h0)) {
      h = h0;
    } else {
      const double extent[3] = {grid_.hi[0] - grid_.lo[0], grid_.hi[1] - grid_.lo[1], grid_.hi[2] - grid_.lo[2]};
      h = solver_.h_estimate(extent, total);
    }
    if (!adaptive) solver_.restore_carried(h, {});
  }
  for (int attempt = 0;; ++attempt) {
    const double radius = 2.0 * h * radius_factor_;
    build_extended(s, radius);
    if (!known)
      for (double& v : ext_.particles.h) v = 0;
    if (adaptive && !subset) solver_.prepare_extended(ext_.particles.size());
    if (subset) {  // the inactive particles' Omega and count of their own last evaluation
      const std::size_t ne = ext_.particles.size();
      std::vector<double> omega(ne, 1.0), count(ne, 0.0);
      for (std::size_t i = 0; i < n; ++i) omega[ext_of_local_[i]] = omega_local_[i], count[ext_of_local_[i]] = count_local_[i];
      solver_.restore_per_particle(std::move(omega), count);
    }
    update_sample(p);
    solver_.set_active_override(&active_);
    solver_.set_global_sample(&sample_);
    solver_.set_cell_grid(&grid_);
    auto unset = [&] {
      solver_.set_active_override(nullptr);
      solver_.set_global_sample(nullptr);
      solver_.set_cell_grid(nullptr);
    };
    try {
      solver_.density(ext_);
    } catch (...) {
      unset();
      throw;
    }
    unset();
    double h_new = solver_.global_h();
    if (adaptive) {  // the largest new h_i of this rank's particles, then of every rank's
      h_new = 0;
      for (std::uint32_t q : ext_of_local_) h_new = std::max(h_new, ext_.particles.h[q]);
      h_new = world().max(h_new);
    }
    if (2.0 * h_new <= radius) break;  // the same h on every rank: the same decision
    if (attempt > 20) throw Error("sph: the halo did not reach the kernel support 2h = " + std::to_string(2 * h_new));
    h = h_new;
    radius_factor_ *= 1.2;
  }
  const Particles& e = ext_.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::uint32_t q = ext_of_local_[i];
    p.rho[i] = e.rho[q];
    p.h[i] = e.h[q];
  }
  if (individual_) {
    const std::vector<double>& omega = solver_.omega_by_particle();
    const std::vector<double> counts = solver_.count_by_particle();
    for (std::size_t i = 0; i < n; ++i)
      if (core.gas_active(i)) {
        const std::uint32_t q = ext_of_local_[i];
        if (adaptive) omega_local_[i] = omega[q];
        count_local_[i] = counts[q];
      }
  }
  // The report over this rank's particles, then every rank's: min, max, and the ranks' medians' median.
  DensityReport& r = solver_.report();
  const std::vector<double> counts = solver_.count_by_particle();
  std::vector<double> mine;
  mine.reserve(p.size());
  for (std::uint32_t q : ext_of_local_) mine.push_back(counts[q]);
  double mn = mine.empty() ? 1e300 : *std::min_element(mine.begin(), mine.end());
  double mx = mine.empty() ? 0.0 : *std::max_element(mine.begin(), mine.end());
  std::vector<double> med;
  if (!mine.empty()) {
    auto mid = mine.begin() + static_cast<std::ptrdiff_t>(mine.size() / 2);
    std::nth_element(mine.begin(), mid, mine.end());
    med.push_back(*mid);
  }
  std::vector<double> meds = world().all_gather(med);
  if (!meds.empty()) {
    auto mid = meds.begin() + static_cast<std::ptrdiff_t>(meds.size() / 2);
    std::nth_element(meds.begin(), mid, meds.end());
    r.neighbours_median = *mid;
  }
  r.neighbours_min = world().min(mn);
  r.neighbours_max = world().max(mx);
  r.unconverged = static_cast<long long>(world().sum(static_cast<double>(r.unconverged)));
}

void DistributedSph::forces(State& s) {
  Particles& p = s.particles;
  Particles& e = ext_.particles;
  const std::size_t n = p.size(), nh = halo_.size();
  if (e.size() != n + nh) throw Error("sph: forces() called before density()");
  constexpr int kFields = 9;  // rho, h, vx, vy, vz, P, cs, u, Omega
  const bool adaptive = solver_.settings().smoothing == Smoothing::Adaptive;
  std::vector<double>& omega = solver_.omega_by_particle();  // extended order (adaptive)
  std::vector<double> own(kFields * n), got(kFields * nh);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = adaptive ? omega[ext_of_local_[i]] : 1.0;
    const double v[kFields] = {p.rho[i], p.h[i], p.vx[i], p.vy[i], p.vz[i], p.P[i], p.cs[i], p.u[i], w};
    std::copy(v, v + kFields, own.begin() + static_cast<std::ptrdiff_t>(kFields * i));
  }
  halo_.fetch(own.data(), got.data(), kFields);
  auto put = [&](std::size_t q, const double* v) {
    e.rho[q] = v[0], e.h[q] = v[1], e.vx[q] = v[2], e.vy[q] = v[3], e.vz[q] = v[4];
    e.P[q] = v[5], e.cs[q] = v[6], e.u[q] = v[7];
    e.ax[q] = e.ay[q] = e.az[q] = 0;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t q = ext_of_local_[i];
    put(q, own.data() + kFields * i);
    e.ax[q] = p.ax[i], e.ay[q] = p.ay[i], e.az[q] = p.az[i];
  }
  for (std::size_t k = 0; k < nh; ++k) {
    put(ext_of_halo_[k], got.data() + kFields * k);
    if (adaptive) omega[ext_of_halo_[k]] = got[kFields * k + 8];
  }
  solver_.refresh_neighbour_density(e);
  if (!wake_ext_.empty()) std::fill(wake_ext_.begin(), wake_ext_.end(), INT8_MIN);
  solver_.set_active_override(&active_);
  try {
    solver_.forces(ext_);
  } catch (...) {
    solver_.set_active_override(nullptr);
    throw;
  }
  solver_.set_active_override(nullptr);
  // The active particles' results (all of this rank's with global steps); the others keep theirs.
  const ActiveSet& core = s.active();
  const std::vector<double>& mu_ext = solver_.last_mu_max();
  const std::vector<double>& drho_ext = solver_.drho_dt();
  if (mu_local_.size() != n) mu_local_.assign(n, 0.0);
  if (individual_ && rho_last_.size() != n) {
    rho_last_.assign(p.rho.begin(), p.rho.end());
    h_last_.assign(p.h.begin(), p.h.end());
    t_last_.assign(n, s.time());
    drho_dt_.assign(n, 0.0);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!core.gas_active(i)) continue;
    const std::uint32_t q = ext_of_local_[i];
    p.ax[i] = e.ax[q], p.ay[i] = e.ay[q], p.az[i] = e.az[q];
    p.dudt[i] = e.dudt[q];
    mu_local_[i] = mu_ext[q];
    if (individual_) {
      rho_last_[i] = p.rho[i], h_last_[i] = p.h[i], t_last_[i] = s.time();
      drho_dt_[i] = drho_ext[q];
    }
  }
  solver_.restore_carried(solver_.global_h(), mu_local_);  // dt_limit reads it in this rank's order
  if (core.wake && !wake_ext_.empty()) {  // the limiter: this rank's wake-ups, and the halo's to their owners
    std::vector<double> halo_wake(nh), mine(n, -1e300);
    for (std::size_t k = 0; k < nh; ++k) halo_wake[k] = wake_ext_[ext_of_halo_[k]];
    halo_.return_max(halo_wake.data(), mine.data());
    for (std::size_t i = 0; i < n; ++i) {
      const int w = std::max<int>(wake_ext_[ext_of_local_[i]], mine[i] > -1e299 ? static_cast<int>(mine[i]) : INT8_MIN);
      if (w > core.wake[i]) core.wake[i] = static_cast<std::int8_t>(w);
    }
  }
}

}  // namespace cloudfall::sph
