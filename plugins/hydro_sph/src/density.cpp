// Density by summation, eq. 2.3: rho_i = sum_j m_j W(r_ij, h), the particle itself included.
#include <algorithm>
#include <cmath>
#include <sstream>

#include <cloudfall/errors.hpp>

#include <omp.h>

#include "density_sum.hpp"
#include "solver.hpp"

namespace cloudfall::sph {

Solver::Solver(const Settings& s) : settings_(s), kernel_(s.dimensions) {
  if (s.dimensions < 1 || s.dimensions > 3) throw Error("sph: dimensions must be 1, 2 or 3");
}

std::size_t Solver::bytes() const {
  std::size_t b = cells_.bytes() + tree_.bytes();
  for (const auto* v : {&count_, &count_of_, &active_points_, &active_groups_}) b += sizeof(std::uint32_t) * v->capacity();
  for (const auto& c : candidates_) b += sizeof(std::uint32_t) * c.leaves.capacity();
  for (const auto* v : {&m_, &h_, &rho_, &omega_, &vx_, &vy_, &vz_, &P_, &cs_, &u_, &mu_max_, &work_, &omega_of_})
    b += sizeof(double) * v->capacity();
  return b;
}

void Solver::prepare_buffers() {
  const std::size_t threads = static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
  if (buffers_.size() < threads) buffers_.resize(threads);
  if (candidates_.size() < threads) candidates_.resize(threads);
}

NeighbourBuffer& Solver::buffer() { return buffers_[static_cast<std::size_t>(omp_get_thread_num())]; }
TreeCandidates& Solver::candidates() { return candidates_[static_cast<std::size_t>(omp_get_thread_num())]; }

void Solver::select_active(const ActiveSet& a, const std::vector<Tree::index_t>* groups) {
  const std::uint8_t* mask = a.of(ParticleType::Gas).mask;
  const std::uint32_t* order = sorted_order();
  if (!groups) {
    const std::size_t n = sorted_size();
    active_points_.clear();
    for (std::size_t k = 0; k < n; ++k)
      if (mask[order[k]]) active_points_.push_back(static_cast<std::uint32_t>(k));
    return;
  }
  active_groups_.clear();
  for (const Tree::index_t g : *groups) {
    const TreeNode& node = tree_.node(g);
    for (std::size_t k = node.first; k < node.first + node.count; ++k) {
      if (mask[order[k]]) {
        active_groups_.push_back(g);
        break;
      }
    }
  }
}

void Solver::build_cells(const Particles& p, double cell_size) {
  cells_.build(p.x.data(), p.y.data(), p.z.data(), p.size(), cell_size, p.domain, settings_.dimensions, cell_grid_);
}

void Solver::check_periodic_radius(const Particles& p, double radius) const {
  for (int a = 0; a < settings_.dimensions; ++a) {
    if (p.domain.periodic[a] && radius > 0.5 * p.domain.length(a)) {
      std::ostringstream msg;
      msg << "sph: kernel support 2h = " << radius << " exceeds half the periodic box length on axis " << a
          << " (" << p.domain.length(a) << "): use more particles or fewer neighbours";
      throw Error(msg.str());
    }
  }
}

void Solver::density(State& s) {
  const Particles& p = s.particles;
  if (p.size() == 0) return;
  individual_ = active_of(s).individual;
  if (individual_ && !external_prediction_) predict_inactive(s);
  if (settings_.smoothing == Smoothing::Global)
    global_density(s);
  else
    adaptive_density(s);
  double hmax = 0;
  for (double h : h_) hmax = std::max(hmax, h);
  check_periodic_radius(p, 2.0 * hmax);

  std::vector<double> counts(count_.begin(), count_.end());
  auto mid = counts.begin() + static_cast<std::ptrdiff_t>(counts.size() / 2);
  std::nth_element(counts.begin(), mid, counts.end());
  report_.neighbours_median = *mid;
  const auto [mn, mx] = std::minmax_element(count_.begin(), count_.end());
  report_.neighbours_min = *mn;
  report_.neighbours_max = *mx;
}

void Solver::global_density(State& s) {
  Particles& p = s.particles;
  const std::size_t n = p.size();
  double h0 = h_global_;
  if (!(h0 > 0)) h0 = p.h[0] > 0 && std::isfinite(p.h[0]) ? p.h[0] : initial_h_estimate(p);

  // Cells for a search radius a little above 2 h0, so that the new h (close to h0) fits them.
  build_cells(p, 2.0 * h0 * kSearchMargin / kCellsPerRadius * kCellSlack);
  const double h = select_global_h(p, h0);
  if (2.0 * h > kCellsPerRadius * cells_.min_cell_width() || h < 0.6 * h0)
    build_cells(p, 2.0 * h / kCellsPerRadius * kCellSlack);  // re-fit the cells to the new h
  h_global_ = h;
  report_.h = h;

  const bool subset = !active_of(s).all();
  m_.resize(n);
  rho_.resize(n);
  omega_.assign(n, 1.0);
  count_.resize(n);
  count_of_.resize(n);
  cells_.gather(p.m.data(), m_.data());
  if (subset) {  // the inactive particles keep h, rho and the count of their own last evaluation
    h_.resize(n);
    cells_.gather(p.h.data(), h_.data());
    cells_.gather(p.rho.data(), rho_.data());
    cells_.gather(count_of_.data(), count_.data());
    select_active(active_of(s), nullptr);
  } else {
    h_.assign(n, h);
  }

  const std::uint32_t* order = cells_.order();
  const double* M = m_.data();
  const double norm = kernel_.norm(h);
  // Every sorted point, or the active ones.
  const std::uint32_t* list = subset ? active_points_.data() : nullptr;
  const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(subset ? active_points_.size() : n);
  const int dims = settings_.dimensions;
#pragma omp parallel for schedule(dynamic, 128)
  for (std::ptrdiff_t sk = 0; sk < sn; ++sk) {
    const std::size_t k = list ? list[sk] : static_cast<std::size_t>(sk);
    const DensitySum sum = density_sum<false>(cells_, k, h, dims, M);
    const double rho = norm * sum.w;  // eq. 2.3
    rho_[k] = rho;
    h_[k] = h;
    count_[k] = static_cast<std::uint32_t>(sum.count);
    count_of_[order[k]] = count_[k];
    p.rho[order[k]] = rho;
    p.h[order[k]] = h;
  }
}

}  // namespace cloudfall::sph
