#include "multigrid_gravity.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "grid_transfer.hpp"
#include "mehrstellen.hpp"
#include "self_potential.hpp"

namespace cloudfall::mg {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

long long round_up(long long v, long long q) { return ((v + q - 1) / q) * q; }

// Cells on one axis for matter extent E at cell width H: matter + two margins, rounded up to a multiple of
// q = 2^(levels-1), at least min_cells.
long long axis_cells(double E, double H, int margin, long long q, long long min_cells) {
  const double c = std::ceil(E / H * (1.0 - 1e-12)) + 2.0 * margin;
  if (!(c < 1e9)) return std::numeric_limits<int>::max();
  return std::max(min_cells, round_up(static_cast<long long>(c), q));
}

// Deterministic sub-sample size for the centre and r₉₀ estimates.
constexpr std::size_t kSample = 65536;

}  // namespace

void validate(const Settings& s) {
  auto bad = [](const std::string& f, const std::string& why) { throw std::invalid_argument("multigrid." + f + ": " + why); };
  if (s.levels < 4) bad("levels", "at least four grids are required (ML91 §6)");
  if (s.levels > 12) bad("levels", "more than 12 grids makes no sense");
  if (s.multipole_order < 2 || s.multipole_order > 40) bad("multipole_order", "must be in [2, 40]");
  if (s.min_vertices < 5) bad("min_vertices", "must be at least 5");
  if (s.deconvolve < 0 || s.deconvolve > 2) bad("deconvolve", "must be 0, 1 or 2");
  // A particle s cells from a face interpolates from vertices ≥ s−1; their differences read Sφ at ≥ s−3,
  // which must be properly filtered: ≥ 1 for the three-point S, ≥ 2 for the five-point one (and ≥ 0 without).
  if (s.margin_cells < (s.deconvolve == 2 ? 5 : 4))
    bad("margin_cells", "must be at least 4 (5 with the five-point deconvolution filter)");
  if (s.coarse_padding < 0) bad("coarse_padding", "must be ≥ 0");
  if (!(s.tolerance > 0)) bad("tolerance", "must be > 0");
  if (s.max_cycles < 1) bad("max_cycles", "must be ≥ 1");
  if (s.pre_sweeps < 0 || s.post_sweeps < 0 || s.pre_sweeps + s.post_sweeps < 1) bad("pre_sweeps", "need at least one smoothing sweep per cycle");
  if (s.gamma != 1 && s.gamma != 2) bad("cycle", "must be V (1) or W (2)");
  if (s.cell_budget < 64) bad("cells", "cell budget too small");
  if (s.sizing == Settings::Sizing::cell_width_over_h && !(s.cell_width_over_h > 0)) bad("cell_width_over_h", "must be > 0");
  if (s.sizing == Settings::Sizing::cells_across && s.cells_across <= 2 * s.margin_cells) bad("cells_across", "must exceed twice margin_cells");
  if (s.sizing == Settings::Sizing::cell_width && !(s.cell_width > 0)) bad("cell_width", "must be > 0");
  if (!(s.coarse_box_ratio >= 1)) bad("coarse_box_ratio", "must be ≥ 1 (the multipole series must converge on the cube's faces)");
  if (!(s.outlier_factor > 1)) bad("outlier_factor", "must be > 1");
  if (s.max_outliers < 0) bad("max_outliers", "must be ≥ 0");
}

MultigridGravity::MultigridGravity(const Settings& s) : s_(s) { validate(s_); }

void MultigridGravity::select_outliers(std::size_t n, const double* x, const double* y, const double* z) {
  inner_.clear();
  outer_.clear();
  if (s_.max_outliers == 0 || n < 16) return;
  // Median centre and r₉₀ from a deterministic sub-sample (every stride-th particle).
  const std::size_t stride = std::max<std::size_t>(1, n / kSample);
  const std::size_t ns = (n + stride - 1) / stride;
  scratch_.resize(ns);
  std::array<double, 3> c{};
  const double* P[3] = {x, y, z};
  for (int a = 0; a < 3; ++a) {
    for (std::size_t q = 0; q < ns; ++q) scratch_[q] = P[a][q * stride];
    std::nth_element(scratch_.begin(), scratch_.begin() + ns / 2, scratch_.end());
    c[a] = scratch_[ns / 2];
  }
  for (std::size_t q = 0; q < ns; ++q) {
    const std::size_t p = q * stride;
    const double dx = x[p] - c[0], dy = y[p] - c[1], dz = z[p] - c[2];
    scratch_[q] = dx * dx + dy * dy + dz * dz;
  }
  const std::size_t k90 = std::min(ns - 1, (ns * 9) / 10);
  std::nth_element(scratch_.begin(), scratch_.begin() + k90, scratch_.end());
  const double r90sq = scratch_[k90];
  if (!(r90sq > 0)) return;
  const double lim = s_.outlier_factor * s_.outlier_factor * r90sq;
  std::size_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
  for (std::size_t p = 0; p < n; ++p) {
    const double dx = x[p] - c[0], dy = y[p] - c[1], dz = z[p] - c[2];
    if (dx * dx + dy * dy + dz * dz > lim) ++count;
  }
  if (count == 0 || count > static_cast<std::size_t>(s_.max_outliers)) return;
  inner_.reserve(n - count);
  outer_.reserve(count);
  for (std::size_t p = 0; p < n; ++p) {
    const double dx = x[p] - c[0], dy = y[p] - c[1], dz = z[p] - c[2];
    (dx * dx + dy * dy + dz * dz > lim ? outer_ : inner_).push_back(static_cast<std::uint32_t>(p));
  }
}

void MultigridGravity::direct_outliers(std::size_t n, const double* x, const double* y, const double* z,
                                       const double* m, const double* h, double G, double* ax, double* ay,
                                       double* az, double* phi, const std::uint8_t* active) {
  // Plummer-softened Newtonian pair terms, ε = ½(h_i + h_j) (0 without h): the outliers are far from
  // everything else by construction, so the softening only matters between two close outliers.
  const std::size_t no = outer_.size();
  const std::size_t ni = inner_.size();
  auto pair = [&](std::size_t i, std::size_t j, double& gx, double& gy, double& gz, double& ph) {
    const double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
    const double eps = h ? 0.5 * (h[i] + h[j]) : 0.0;
    const double r2 = dx * dx + dy * dy + dz * dz + eps * eps;
    if (r2 <= 0) return;
    const double ir = 1.0 / std::sqrt(r2), ir3 = ir * ir * ir;
    gx += G * m[j] * dx * ir3;
    gy += G * m[j] * dy * ir3;
    gz += G * m[j] * dz * ir3;
    ph -= G * m[j] * ir;
  };
  // Inner particles: the field of the outliers (harmonic inside the grid box, added on top of the grid field).
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < ni; ++q) {
    const std::size_t i = inner_[q];
    if (active && !active[i]) continue;
    double gx = 0, gy = 0, gz = 0, ph = 0;
    for (std::size_t o = 0; o < no; ++o) pair(i, outer_[o], gx, gy, gz, ph);
    ax[i] += gx;
    ay[i] += gy;
    az[i] += gz;
    phi[i] += ph;
  }
  // Outliers: everything else, by direct summation in index order.
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t o = 0; o < no; ++o) {
    const std::size_t i = outer_[o];
    if (active && !active[i]) continue;
    double gx = 0, gy = 0, gz = 0, ph = 0;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) pair(i, j, gx, gy, gz, ph);
    if (s_.accumulate) {
      ax[i] += gx;
      ay[i] += gy;
      az[i] += gz;
    } else {
      ax[i] = gx;
      ay[i] = gy;
      az[i] = gz;
    }
    phi[i] = ph;
  }
}

int MultigridGravity::add_extrapolated(Grid3D& dst, const Grid3D& last, const Grid3D& before) {
  const double H = dst.H;
  auto usable = [&](const Grid3D& d) { return !d.v.empty() && d.H < 2 * H && d.H > 0.5 * H; };
  if (!usable(last)) return 0;
  // The field at the last solve's time, and its rate of change from the one before: extrapolated
  // linearly to this solve's time (r at most 2; not with unknown or repeated times).
  const WarmState& w = warm_;
  double r = 0;
  if (usable(before) && w.time > w.previous_time && time_ >= w.time)
    r = std::min(2.0, (time_ - w.time) / (w.time - w.previous_time));
  tmp3_.like(dst);
  interpolate_cubic_onto(last, tmp3_, tmp1_, tmp2_);  // 0 outside the old box
  if (r > 0) {
    tmp4_.like(dst);
    interpolate_cubic_onto(before, tmp4_, tmp1_, tmp2_);
  }
  const int nx = dst.nx, ny = dst.ny, nz = dst.nz;
#pragma omp parallel for schedule(static) if (dst.size() >= kOmpMinPoints)
  for (int k = 1; k < nz - 1; ++k)
    for (int j = 1; j < ny - 1; ++j)
      for (int i = 1; i < nx - 1; ++i) {
        const double d = tmp3_(i, j, k);
        dst(i, j, k) += r > 0 ? d + r * (d - tmp4_(i, j, k)) : d;
      }
  return r > 0 ? 2 : 1;
}

SolveStats MultigridGravity::compute(std::size_t n, const double* x, const double* y, const double* z, const double* m,
                                     const double* h, double G, double* ax, double* ay, double* az, double* phi,
                                     const std::uint8_t* active) {
  SolveStats st;
  const auto t_start = Clock::now();
  if (n == 0) return st;
  if (n > std::numeric_limits<std::uint32_t>::max()) throw std::invalid_argument("multigrid: too many particles");
  if (s_.sizing == Settings::Sizing::cell_width_over_h && !h)
    throw std::invalid_argument("multigrid: cell width given as a multiple of h, but no h supplied");

  select_outliers(n, x, y, z);
  const bool use_idx = !outer_.empty();
  const std::uint32_t* idx = use_idx ? inner_.data() : nullptr;
  const std::size_t ni = use_idx ? inner_.size() : n;
  st.outliers = outer_.size();
  auto P = [&](std::size_t q) { return use_idx ? static_cast<std::size_t>(inner_[q]) : q; };

  // Bounding box and centre of mass of the gridded particles (block sums, deterministic).
  double lo[3] = {1e308, 1e308, 1e308}, hi[3] = {-1e308, -1e308, -1e308};
  {
    double l0 = lo[0], l1 = lo[1], l2 = lo[2], h0 = hi[0], h1 = hi[1], h2 = hi[2];
#pragma omp parallel for schedule(static) reduction(min : l0, l1, l2) reduction(max : h0, h1, h2)
    for (std::size_t q = 0; q < ni; ++q) {
      const std::size_t p = P(q);
      l0 = std::min(l0, x[p]);
      h0 = std::max(h0, x[p]);
      l1 = std::min(l1, y[p]);
      h1 = std::max(h1, y[p]);
      l2 = std::min(l2, z[p]);
      h2 = std::max(h2, z[p]);
    }
    lo[0] = l0; lo[1] = l1; lo[2] = l2; hi[0] = h0; hi[1] = h1; hi[2] = h2;
  }
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(lo[a]) || !std::isfinite(hi[a])) throw std::invalid_argument("multigrid: non-finite particle position");
  double com[3] = {0, 0, 0}, mtot = 0;
  {
    constexpr std::size_t block = 8192;
    const std::size_t nb = (ni + block - 1) / block;
    std::vector<std::array<double, 4>> part(nb);
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < nb; ++b) {
      std::array<double, 4> s{0, 0, 0, 0};
      for (std::size_t q = b * block; q < std::min(ni, (b + 1) * block); ++q) {
        const std::size_t p = P(q);
        s[0] += m[p] * x[p];
        s[1] += m[p] * y[p];
        s[2] += m[p] * z[p];
        s[3] += m[p];
      }
      part[b] = s;
    }
    for (const auto& s : part) {
      com[0] += s[0];
      com[1] += s[1];
      com[2] += s[2];
      mtot += s[3];
    }
    if (mtot > 0)
      for (double& c : com) c /= mtot;
    else
      for (int a = 0; a < 3; ++a) com[a] = 0.5 * (lo[a] + hi[a]);
  }

  // --- Fine grid sizing -------------------------------------------------------------------------------
  const long long q = 1LL << (s_.levels - 1);
  const long long min_cells = round_up(std::max(s_.min_vertices - 1, 2 * s_.margin_cells), q);
  double E[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  const double Emax = std::max({E[0], E[1], E[2]});
  if (s_.cubic_fine_box) E[0] = E[1] = E[2] = Emax;
  auto cells_at = [&](double H, long long C[3]) {
    long long prod = 1;
    for (int a = 0; a < 3; ++a) {
      C[a] = axis_cells(E[a], H, s_.margin_cells, q, min_cells);
      prod = (prod > (1LL << 40) / std::max(1LL, C[a])) ? (1LL << 40) : prod * C[a];
    }
    return prod;
  };
  auto median_h = [&]() {
    const std::size_t stride = std::max<std::size_t>(1, ni / kSample);
    const std::size_t ns = (ni + stride - 1) / stride;
    scratch_.resize(ns);
    for (std::size_t k = 0; k < ns; ++k) scratch_[k] = h[P(k * stride)];
    std::nth_element(scratch_.begin(), scratch_.begin() + ns / 2, scratch_.end());
    return scratch_[ns / 2];
  };
  double H = 0;
  switch (s_.sizing) {
    case Settings::Sizing::cell_budget:
      if (Emax > 0) {
        // Smallest H whose rounded box fits the budget (the box cell count is non-increasing in H).
        long long C[3];
        double Hhi = Emax;  // few cells: passes (or is the minimum box)
        const long long budget = std::max(s_.cell_budget, cells_at(Hhi * 1e6, C));
        double Hlo = Emax / std::cbrt(static_cast<double>(budget)) / 4.0;
        while (cells_at(Hlo, C) <= budget) Hlo *= 0.5;
        while (cells_at(Hhi, C) > budget) Hhi *= 2.0;
        for (int it = 0; it < 100 && Hhi - Hlo > 1e-13 * Hhi; ++it) {
          const double Hm = 0.5 * (Hlo + Hhi);
          (cells_at(Hm, C) <= budget ? Hhi : Hlo) = Hm;
        }
        H = Hhi;
        // Shrink H so that the matter and margins exactly fill the rounded box along its tightest axis.
        cells_at(H, C);
        double Hfit = 0;
        for (int a = 0; a < 3; ++a)
          if (E[a] > 0 && C[a] > min_cells) Hfit = std::max(Hfit, E[a] / static_cast<double>(C[a] - 2 * s_.margin_cells));
        if (Hfit > 0 && Hfit < H) {
          long long C2[3];
          if (cells_at(Hfit * (1 + 1e-12), C2) <= budget) H = Hfit * (1 + 1e-12);
        }
      } else {
        H = h ? median_h() : 0.0;  // all particles at one point: the box size is arbitrary
        if (!(H > 0)) H = 1.0;
      }
      break;
    case Settings::Sizing::cell_width_over_h:
      H = s_.cell_width_over_h * median_h();
      break;
    case Settings::Sizing::cells_across:
      H = Emax > 0 ? Emax / static_cast<double>(s_.cells_across - 2 * s_.margin_cells) * (1 + 1e-12) : (h ? median_h() : 0.0);
      if (!(H > 0)) H = 1.0;
      break;
    case Settings::Sizing::cell_width:
      H = s_.cell_width;
      break;
  }
  if (!(H > 0) || !std::isfinite(H)) throw std::invalid_argument("multigrid: cell width is not positive (check h)");
  long long C[3];
  double fo[3];
  // Warm start with regrid > 0: the previous lattice is kept while its cell width lies within [H, (1 + regrid) H] of
  // this fresh sizing (so the budget still holds) and the matter, with its margins, fits the box
  // moved by whole cells to be centred on it. A new lattice is sized (1 + regrid/4) H, so that it
  // can follow the matter both ways before it must be replaced.
  bool warm = false;
  if (s_.warm_start && s_.regrid > 0 && !warm_.detail.v.empty() && warm_.detail.H >= H * (1 - 1e-12) &&
      warm_.detail.H <= H * (1 + s_.regrid)) {
    const double Hp = warm_.detail.H;
    cells_at(Hp, C);
    const double po[3] = {warm_.detail.x0, warm_.detail.y0, warm_.detail.z0};
    warm = true;
    for (int a = 0; a < 3; ++a) {
      const double ideal = 0.5 * (lo[a] + hi[a]) - 0.5 * static_cast<double>(C[a]) * Hp;
      fo[a] = po[a] + static_cast<double>(std::llround((ideal - po[a]) / Hp)) * Hp;  // whole cells
      const double need = s_.margin_cells * Hp * (1 - 1e-9);
      if (lo[a] - fo[a] < need || fo[a] + static_cast<double>(C[a]) * Hp - hi[a] < need) warm = false;
    }
    if (warm) H = Hp;
  }
  if (!warm && s_.warm_start && !warm_.detail.v.empty() && s_.sizing != Settings::Sizing::cell_width)
    H *= 1 + 0.25 * s_.regrid;
  const long long total = cells_at(H, C);
  if (total > s_.max_cells)
    throw std::runtime_error("multigrid: the fine grid would need " + std::to_string(total) + " cells (max_cells " +
                             std::to_string(s_.max_cells) + ")");
  const double Hc = 2.0 * H;
  // Fine box centred on the matter's bounding box (warm: to within half a cell, on the kept lattice).
  if (!warm)
    for (int a = 0; a < 3; ++a) fo[a] = 0.5 * (lo[a] + hi[a]) - 0.5 * static_cast<double>(C[a]) * H;
  // Coarse cube: cell 2H, centred on the fine box to within half a coarse cell, its vertices on the fine
  // lattice's even vertices; at least (2 + coarse_padding) coarse cells beyond every fine face (the cubic
  // interpolation needs 2), and its inscribed sphere about the centre of mass coarse_box_ratio times
  // larger than the matter (so that the multipole series converges quickly on its faces).
  double rmax2 = 0;
#pragma omp parallel for schedule(static) reduction(max : rmax2)
  for (std::size_t k = 0; k < ni; ++k) {
    const std::size_t p = P(k);
    const double dx = x[p] - com[0], dy = y[p] - com[1], dz = z[p] - com[2];
    rmax2 = std::max(rmax2, dx * dx + dy * dy + dz * dz);
  }
  long long Nc = 0;
  for (int a = 0; a < 3; ++a) Nc = std::max(Nc, C[a] / 2 + 2 * (2 + s_.coarse_padding));
  {
    double off = 0;  // centre of mass offset from the box centre
    for (int a = 0; a < 3; ++a) off = std::max(off, std::abs(com[a] - 0.5 * (lo[a] + hi[a])));
    // The assigned mass reaches 2Hc beyond the outermost particle; (MP1) converges as (r_mass/r)^(l+1).
    const double need_half = s_.coarse_box_ratio * (std::sqrt(rmax2) + 2.0 * Hc) + off + Hc;
    Nc = std::max(Nc, static_cast<long long>(std::ceil(2.0 * need_half / Hc)));
  }
  Nc = round_up(Nc, q);
  int oc[3];
  double co[3];
  for (int a = 0; a < 3; ++a) {
    oc[a] = static_cast<int>((Nc - C[a] / 2) / 2);
    co[a] = fo[a] - oc[a] * Hc;
  }
  st.H = H;
  st.nx = static_cast<int>(C[0] + 1);
  st.ny = static_cast<int>(C[1] + 1);
  st.nz = static_cast<int>(C[2] + 1);
  st.coarse_n = static_cast<int>(Nc + 1);
  st.x0 = fo[0]; st.y0 = fo[1]; st.z0 = fo[2];
  st.cx0 = co[0]; st.cy0 = co[1]; st.cz0 = co[2];
  st.fine_cells = total;
  st.coarse_cells = Nc * Nc * Nc;
  const double four_pi_G = 4.0 * M_PI * G;

  MultigridParams mp;
  mp.levels = s_.levels;
  mp.pre_sweeps = s_.pre_sweeps;
  mp.post_sweeps = s_.post_sweeps;
  mp.gamma = s_.gamma;
  mp.max_cycles = s_.max_cycles;
  mp.min_cycles = 1;
  mp.last_sweep_change = s_.last_sweep_change;
  st.t_setup = seconds_since(t_start);

  // --- 1. Coarse cubical box -----------------------------------------------------------------------------
  auto t0 = Clock::now();
  rho_c_.H = Hc;
  rho_c_.x0 = co[0];
  rho_c_.y0 = co[1];
  rho_c_.z0 = co[2];
  rho_c_.resize(static_cast<int>(Nc + 1), static_cast<int>(Nc + 1), static_cast<int>(Nc + 1));
  assigner_.assign(rho_c_, ni, idx, x, y, z, m);
  const double rho_c_max = *std::max_element(rho_c_.v.begin(), rho_c_.v.end());
  b_spline_sharpen(rho_c_, tmp1_, s_.deconvolve);
  mehrstellen_rhs(rho_c_, four_pi_G, rhs_c_);
  phi_c_.like(rho_c_);
  if (s_.multipole_from_particles)
    multipole_.compute(ni, idx, x, y, z, m, com[0], com[1], com[2], s_.multipole_order);
  else
    multipole_.compute_from_grid(rho_c_, com[0], com[1], com[2], s_.multipole_order);
  {
    const int nc = phi_c_.nx;
#pragma omp parallel for schedule(static)
    for (int k = 0; k < nc; ++k)
      for (int j = 0; j < nc; ++j)
        for (int i = 0; i < nc; ++i)
          if (phi_c_.on_boundary(i, j, k))
            phi_c_(i, j, k) = -G * multipole_.potential_over_minus_G(co[0] + i * Hc, co[1] + j * Hc, co[2] + k * Hc);
  }
  const double tol_c = s_.coarse_tolerance * four_pi_G * std::max(rho_c_max, 1e-300) * Hc * Hc;
  // Warm start: the coarse cube from its last solutions (extrapolated in time), else full multigrid.
  const bool coarse_warm = s_.warm_start && add_extrapolated(phi_c_, warm_.coarse, warm_.coarse_previous) != 0;
  const MultigridStats sc = coarse_warm ? coarse_solver_.solve(phi_c_, rhs_c_, tol_c, mp)
                                        : coarse_solver_.solve_fmg(phi_c_, rhs_c_, tol_c, mp);
  st.coarse_cycles = sc.cycles;
  st.coarse_work = sc.work;
  st.coarse_change = sc.last_change / tol_c;
  st.t_coarse = seconds_since(t0);

  // --- 2. Snug fine box ----------------------------------------------------------------------------------
  t0 = Clock::now();
  rho_f_.H = H;
  rho_f_.x0 = fo[0];
  rho_f_.y0 = fo[1];
  rho_f_.z0 = fo[2];
  rho_f_.resize(st.nx, st.ny, st.nz);
  assigner_.assign(rho_f_, ni, idx, x, y, z, m);
  const double rho_f_max = *std::max_element(rho_f_.v.begin(), rho_f_.v.end());
  b_spline_sharpen(rho_f_, tmp1_, s_.deconvolve);
  mehrstellen_rhs(rho_f_, four_pi_G, rhs_f_);
  phi_f_.like(rho_f_);
  interpolate_cubic(phi_c_, oc[0], oc[1], oc[2], phi_f_, /*interior_only=*/false, tmp1_, tmp2_);
  if (s_.warm_start) {
    guess_.like(phi_f_);
    guess_.v = phi_f_.v;
    st.warm = add_extrapolated(phi_f_, warm_.detail, warm_.previous);
  }
  const double tol_f = s_.tolerance * four_pi_G * std::max(rho_f_max, 1e-300) * H * H;
  const MultigridStats sf = fine_solver_.solve(phi_f_, rhs_f_, tol_f, mp);
  if (s_.warm_start) {
    // Two solves at one time (a resume's first, or an evaluation repeated) keep the older detail.
    if (!(time_ == warm_.time)) {
      std::swap(warm_.previous, warm_.detail);
      std::swap(warm_.coarse_previous, warm_.coarse);
      warm_.previous_time = warm_.time;
    }
    warm_.detail.like(phi_f_);
    const std::size_t nv = phi_f_.v.size();
    for (std::size_t i = 0; i < nv; ++i) warm_.detail.v[i] = phi_f_.v[i] - guess_.v[i];
    warm_.coarse = phi_c_;
    warm_.time = time_;
  }
  st.fine_cycles = sf.cycles;
  st.fine_work = sf.work;
  st.fine_change = sf.last_change / tol_f;
  st.converged = sc.converged && sf.converged;
  st.work_fine_sweeps = sf.work + sc.work * static_cast<double>(phi_c_.size()) / static_cast<double>(phi_f_.size());
  st.t_fine = seconds_since(t0);


  // --- 3. Forces on the grid and back to the particles ---------------------------------------------------
  t0 = Clock::now();
  phis_.like(phi_f_);
  phis_.v = phi_f_.v;
  b_spline_sharpen(phis_, tmp1_, s_.deconvolve);
  {
    const int nx = phis_.nx, ny = phis_.ny, nz = phis_.nz;
    const std::ptrdiff_t sy = phis_.sy(), sz = phis_.sz();
    field4_.assign(4 * phis_.size(), 0.0);
    const double c = 1.0 / (12.0 * H);
#pragma omp parallel for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        const std::size_t base = phis_.idx(0, j, k);
        const double* p = phis_.v.data() + base;
        double* f = field4_.data() + 4 * base;
        const bool inner_row = k >= 2 && k < nz - 2 && j >= 2 && j < ny - 2;
        for (int i = 0; i < nx; ++i) {
          f[4 * i + 3] = p[i];
          if (!inner_row || i < 2 || i >= nx - 2) continue;
          const double* q = p + i;
          // g = −∂φ/∂x by (φ₋₂ − 8φ₋₁ + 8φ₊₁ − φ₊₂)/(12H), fourth order (docs/physics/multigrid.md §5)
          f[4 * i + 0] = -c * (q[-2] - 8.0 * q[-1] + 8.0 * q[1] - q[2]);
          f[4 * i + 1] = -c * (q[-2 * sy] - 8.0 * q[-sy] + 8.0 * q[sy] - q[2 * sy]);
          f[4 * i + 2] = -c * (q[-2 * sz] - 8.0 * q[-sz] + 8.0 * q[sz] - q[2 * sz]);
        }
      }
  }
  // The assigner's last sort is the fine grid's (planes of the longest axis): visit particles in that order.
  interpolate_field4(phis_, field4_, ni, idx, x, y, z, ax, ay, az, phi, s_.accumulate, assigner_.order().data(),
                     active);
  if (s_.subtract_self_potential) {
    // φ_p −= φ_self(p) = −G m_p K(t_p)/H (self_potential.hpp): phi then holds the other particles' potential.
    const SelfPotential& sp = self_potential_table(s_.deconvolve);
    const double invH = 1.0 / H;
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < ni; ++k) {
      const std::size_t p = P(k);
      if (active && !active[p]) continue;
      const double sx = (x[p] - fo[0]) * invH, sy = (y[p] - fo[1]) * invH, sz = (z[p] - fo[2]) * invH;
      phi[p] += G * m[p] * sp.K(sx - std::floor(sx), sy - std::floor(sy), sz - std::floor(sz)) * invH;
    }
  }
  st.t_forces = seconds_since(t0);
  if (!outer_.empty()) {
    t0 = Clock::now();
    direct_outliers(n, x, y, z, m, h, G, ax, ay, az, phi, active);
    st.t_direct = seconds_since(t0);
  }
  st.t_total = seconds_since(t_start);
  return st;
}

}  // namespace cloudfall::mg
