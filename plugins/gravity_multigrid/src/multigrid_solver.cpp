#include "multigrid_solver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "grid_transfer.hpp"
#include "mehrstellen.hpp"

namespace cloudfall::mg {

bool MultigridSolver::admissible(int n, int levels) {
  if (levels < 1) return false;
  const int q = 1 << (levels - 1);
  return n >= q + 1 && (n - 1) % q == 0;
}

void MultigridSolver::build(const Grid3D& top, int levels) {
  if (!admissible(top.nx, levels) || !admissible(top.ny, levels) || !admissible(top.nz, levels))
    throw std::invalid_argument("multigrid: vertex counts " + std::to_string(top.nx) + "x" + std::to_string(top.ny) +
                                "x" + std::to_string(top.nz) + " are not of the form 2^" + std::to_string(levels - 1) +
                                " m + 1");
  lv_.resize(levels);
  for (int l = 0; l < levels; ++l) {
    Level& L = lv_[l];
    if (l == 0) {
      L.u.like(top);
    } else {
      const Grid3D& up = lv_[l - 1].u;
      L.u.H = 2.0 * up.H;
      L.u.x0 = up.x0;
      L.u.y0 = up.y0;
      L.u.z0 = up.z0;
      L.u.resize((up.nx - 1) / 2 + 1, (up.ny - 1) / 2 + 1, (up.nz - 1) / 2 + 1);
    }
    L.f.like(L.u);
    L.r.like(L.u);
  }
}

void MultigridSolver::coarsest(int l, const MultigridParams& p) {
  Level& L = lv_[l];
  // Optimal SOR factor for the model problem on this grid (the Mehrstellen operator has nearly the same
  // spectrum as the 7-point one); in the 4-colour ordering SOR stays deterministic.
  const int nmax = std::max({L.u.nx, L.u.ny, L.u.nz}) - 1;
  const double omega = 2.0 / (1.0 + std::sin(M_PI / std::max(nmax, 2)));
  double first = -1.0;
  double fmax = 0.0;
  for (double x : L.f.v) fmax = std::max(fmax, std::abs(x));
  const double floor = 1e-7 * fmax * L.u.H * L.u.H;
  for (int s = 0; s < p.coarsest_max_sweeps; ++s) {
    const double ch = mehrstellen_smooth(L.u, L.f, nmax <= 2 ? 1.0 : omega);
    work_ += static_cast<double>(L.u.size());
    if (first < 0.0) first = ch;
    if (ch <= 1e-3 * first || ch <= floor) break;
  }
}

void MultigridSolver::cycle(int l, const MultigridParams& p) {
  if (l == static_cast<int>(lv_.size()) - 1) {
    coarsest(l, p);
    return;
  }
  Level& L = lv_[l];
  Level& C = lv_[l + 1];
  const double n = static_cast<double>(L.u.size());
  for (int s = 0; s < p.pre_sweeps; ++s) mehrstellen_smooth(L.u, L.f);
  mehrstellen_residual(L.u, L.f, L.r);
  work_ += n * (p.pre_sweeps + 1);
  restrict_full_weighting(L.r, C.f);
  std::fill(C.u.v.begin(), C.u.v.end(), 0.0);
  for (int g = 0; g < p.gamma; ++g) cycle(l + 1, p);
  prolong_linear_add(C.u, L.u);
  for (int s = 0; s < p.post_sweeps; ++s) last_sweep_ = mehrstellen_smooth(L.u, L.f);
  work_ += n * p.post_sweeps;
}

double MultigridSolver::run_cycles(double tol_change, const MultigridParams& p, MultigridStats& st) {
  Grid3D& u = lv_[top_].u;
  double change = 0.0;
  for (int c = 0; c < p.max_cycles; ++c) {
    // The change of the cycle's last sweep, or of the whole cycle (which needs the grid before it).
    const bool whole_cycle = !p.last_sweep_change || p.post_sweeps == 0;
    if (whole_cycle) prev_.v = u.v;
    cycle(top_, p);
    change = last_sweep_;
    if (whole_cycle) {
      change = 0.0;
      const std::size_t n = u.v.size();
      const double* a = u.v.data();
      const double* b = prev_.v.data();
#pragma omp parallel for schedule(static) reduction(max : change) if (n >= kOmpMinPoints)
      for (std::size_t i = 0; i < n; ++i) change = std::max(change, std::abs(a[i] - b[i]));
    }
    ++st.cycles;
    st.last_change = change;
    if (st.cycles >= p.min_cycles && change < tol_change) {
      st.converged = true;
      break;
    }
  }
  return change;
}

MultigridStats MultigridSolver::solve(Grid3D& u, const Grid3D& f, double tol_change, const MultigridParams& p) {
  build(u, p.levels);
  MultigridStats st;
  work_ = 0.0;
  top_ = 0;
  lv_[0].u.v = u.v;
  lv_[0].f.v = f.v;
  run_cycles(tol_change, p, st);
  st.work = work_ / static_cast<double>(u.size());
  u.v = lv_[0].u.v;
  return st;
}

MultigridStats MultigridSolver::solve_fmg(Grid3D& u, const Grid3D& f, double tol_change, const MultigridParams& p) {
  build(u, p.levels);
  MultigridStats st;
  work_ = 0.0;
  const int L = p.levels;
  lv_[0].u.v = u.v;
  lv_[0].f.v = f.v;
  for (int l = 1; l < L; ++l) {
    restrict_full_weighting(lv_[l - 1].f, lv_[l].f);
    std::fill(lv_[l].u.v.begin(), lv_[l].u.v.end(), 0.0);
    inject_boundary(lv_[l - 1].u, lv_[l].u);
  }
  // The FMG interior interpolation overwrites the top level's interior; its boundary stays.
  coarsest(L - 1, p);
  for (int l = L - 2; l >= 0; --l) {
    interpolate_cubic(lv_[l + 1].u, 0, 0, 0, lv_[l].u, /*interior_only=*/true, tmp1_, tmp2_);
    // One cycle at this level: its own f (restricted full right side) is still intact, since cycles only
    // overwrite the levels below the one they start on.
    top_ = l;
    if (l > 0) {
      cycle(l, p);
    }
  }
  top_ = 0;
  run_cycles(tol_change, p, st);
  st.work = work_ / static_cast<double>(u.size());
  u.v = lv_[0].u.v;
  return st;
}

}  // namespace cloudfall::mg
