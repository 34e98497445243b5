#include "multigrid_plugin.hpp"

#include <cloudfall/comm.hpp>

#include <cloudfall/errors.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

namespace cloudfall::plugins {

namespace {

using Sizing = mg::Settings::Sizing;
enum class MultipoleSource { Grid, Particles };
enum class Cycle { V = 1, W = 2 };  // the cycle index gamma
enum class Change { Cycle, Sweep };  // what the stopping rule measures

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

}  // namespace

ParamSpec MultigridGravityModule::describe() {
  const mg::Settings d;
  ParamSpec s("multigrid",
              "self-gravity by multigrid on a snug fine grid with a coarse cubical box for its boundary (ML91 sec. 6), "
              "fourth-order Mehrstellen scheme");
  s.choice("sizing", Sizing::cell_budget,
           {{"cells", Sizing::cell_budget},
            {"cell_width_over_h", Sizing::cell_width_over_h},
            {"cells_across", Sizing::cells_across},
            {"cell_width", Sizing::cell_width}},
           "how the fine cell width H is chosen: cells (a cell budget, ML91's ~80,000), cell_width_over_h "
           "(H = factor x median h), cells_across (cells along the longest axis), cell_width (H given)");
  s.optional<long long>("cells", d.cell_budget, "fine-grid cell budget with sizing: cells (ML91: ~80,000)")
      .min(512)
      .max(1.0e9);
  s.optional<double>("cell_width_over_h", d.cell_width_over_h,
                     "H / median h with sizing: cell_width_over_h (ML91: H may go up to 2h)")
      .min_exclusive(0.0)
      .max(100.0);
  s.optional<long long>("cells_across", d.cells_across,
                        "fine cells along the longest axis, margins included, with sizing: cells_across")
      .min(16)
      .max(4096);
  s.optional<double>("cell_width", 0.05, "fine cell width H with sizing: cell_width").unit("code").min_exclusive(0.0);
  s.optional<long long>("levels", d.levels, "number of multigrid grids, each with twice the cell width of the next finer (ML91: 4)")
      .range(4, 12);
  s.optional<long long>("min_vertices", d.min_vertices, "minimum vertex count of the fine grid on any axis (ML91: 17)")
      .range(5, 1025);
  s.optional<long long>("margin_cells", d.margin_cells,
                        "fine cells between the matter and each face of the fine box (>= 5 with deconvolve 2, >= 4 otherwise)")
      .range(4, 64);
  s.optional<long long>("multipole_order", d.multipole_order,
                        "highest multipole order l of the coarse cube's surface potential (2 = quadrupole)")
      .range(2, 40);
  s.choice("multipole_source", MultipoleSource::Grid,
           {{"grid", MultipoleSource::Grid}, {"particles", MultipoleSource::Particles}},
           "moments from the coarse grid's vertex masses (grid: cost independent of N) or from the particles");
  s.optional<double>("coarse_box_ratio", d.coarse_box_ratio,
                     "the coarse cube's half-side is at least this times the matter's radius about the centre of mass")
      .range(1.0, 10.0);
  s.optional<bool>("cubic_fine_box", d.cubic_fine_box,
                   "make the fine box a cube as well (the pre-1991 scheme, for comparison); false: snug rectangular box");
  s.optional<double>("tolerance", d.tolerance,
                     "stop the fine grid when the largest change of phi (see change) is below tolerance x 4 pi G rho_max H^2 "
                     "(ML91: 1e-5)")
      .min_exclusive(0.0)
      .max(1.0);
  s.optional<double>("coarse_tolerance", d.coarse_tolerance,
                     "the coarse cube's stopping rule: largest change of phi below coarse_tolerance x 4 pi G rho_max (2H)^2")
      .min_exclusive(0.0)
      .max(1.0);
  s.choice("change", d.last_sweep_change ? Change::Sweep : Change::Cycle, {{"cycle", Change::Cycle}, {"sweep", Change::Sweep}},
           "what the stopping rule measures: the change of phi over a whole cycle, or over the cycle's last sweep");
  s.optional<bool>("warm_start", d.warm_start,
                   "start the coarse cube from its last two solutions and the fine box from the coarse solution plus "
                   "its last two details (fine solution less coarse guess), extrapolated in time; false: ML91's start");
  s.optional<double>("regrid", d.regrid,
                     "with warm_start, > 0: keep the fine lattice while its cell width is within (1 + regrid) of a fresh "
                     "sizing's, moving the box in whole cells (coarsens the grid by up to regrid); 0: the paper's sizing")
      .min(0.0)
      .max(1.0);
  s.optional<long long>("max_cycles", d.max_cycles, "most multigrid cycles per grid and solve").range(1, 1000);
  s.choice("cycle", Cycle::V, {{"V", Cycle::V}, {"W", Cycle::W}}, "multigrid cycle: V or W");
  s.optional<long long>("pre_sweeps", d.pre_sweeps, "coloured Gauss-Seidel sweeps before each coarse-grid correction")
      .range(0, 10);
  s.optional<long long>("post_sweeps", d.post_sweeps, "coloured Gauss-Seidel sweeps after each coarse-grid correction")
      .range(0, 10);
  s.optional<long long>("deconvolve", d.deconvolve,
                        "B-spline deconvolution filter on rho and phi: 0 none (ML91 as printed), 1 three-point, 2 five-point "
                        "(cancels the kernel's O(H^2) smoothing and its l=4 anisotropy)")
      .range(0, 2);
  s.optional<bool>("subtract_self_potential", d.subtract_self_potential,
                   "remove each particle's own smoothed grid potential (-G m K/H, K = 1.64...1.99) from phi, so that "
                   "phi is the potential of the other particles, as with direct summation");
  s.optional<double>("outlier_factor", d.outlier_factor,
                     "particles farther than this x r90 from the median centre are coupled by direct summation, off the grid")
      .min_exclusive(1.0);
  s.optional<long long>("max_outliers", d.max_outliers, "most particles treated as outliers (0: none; more: all on the grid)")
      .range(0, 100000);
  s.optional<long long>("max_cells", d.max_cells, "refuse a fine grid of more cells than this (a run-away particle guard)")
      .min(4096)
      .max(4.0e9);
  declare_gravity_time_step(s, "the fine cell width H (the mass-assignment kernel is the M4 spline with h = H)");
  // Keys that belong to another sizing mode are errors, not silently ignored.
  for (const char* key : {"cells", "cell_width_over_h", "cells_across", "cell_width"}) s.only_with(key, "sizing", key);
  return s;
}

mg::Settings MultigridGravityModule::settings_from(const Params& p) {
  mg::Settings s;
  s.sizing = p.get<Sizing>("sizing");
  s.cell_budget = p.get<long long>("cells");
  s.cell_width_over_h = p.get<double>("cell_width_over_h");
  s.cells_across = p.get<int>("cells_across");
  s.cell_width = p.get<double>("cell_width");
  s.levels = p.get<int>("levels");
  s.min_vertices = p.get<int>("min_vertices");
  s.margin_cells = p.get<int>("margin_cells");
  s.multipole_order = p.get<int>("multipole_order");
  s.multipole_from_particles = p.get<MultipoleSource>("multipole_source") == MultipoleSource::Particles;
  s.coarse_box_ratio = p.get<double>("coarse_box_ratio");
  s.cubic_fine_box = p.get<bool>("cubic_fine_box");
  s.tolerance = p.get<double>("tolerance");
  s.coarse_tolerance = p.get<double>("coarse_tolerance");
  s.last_sweep_change = p.get<Change>("change") == Change::Sweep;
  s.warm_start = p.get<bool>("warm_start");
  s.regrid = p.get<double>("regrid");
  s.max_cycles = p.get<int>("max_cycles");
  s.gamma = static_cast<int>(p.get<Cycle>("cycle"));
  s.pre_sweeps = p.get<int>("pre_sweeps");
  s.post_sweeps = p.get<int>("post_sweeps");
  s.deconvolve = p.get<int>("deconvolve");
  s.subtract_self_potential = p.get<bool>("subtract_self_potential");
  s.outlier_factor = p.get<double>("outlier_factor");
  s.max_outliers = p.get<int>("max_outliers");
  s.max_cells = p.get<long long>("max_cells");
  s.accumulate = false;  // the solve writes g into the plugin's arrays; the plugin adds them to a (and keeps them for dt)

  if (s.deconvolve == 2 && s.margin_cells < 5)
    p.error("margin_cells", "must be at least 5 with deconvolve: 2 (the five-point filter needs two more vertices)");
  if (s.sizing == mg::Settings::Sizing::cells_across && s.cells_across <= 2 * s.margin_cells)
    p.error("cells_across", "must exceed twice margin_cells");
  if (s.pre_sweeps + s.post_sweeps < 1) p.error("post_sweeps", "need at least one smoothing sweep per cycle");
  try {
    mg::validate(s);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("gravity (multigrid): ") + e.what());
  }
  return s;
}

MultigridGravityModule::MultigridGravityModule(const Params& p, const RunContext&)
    : gravity_(settings_from(p)), dt_accuracy_(p.get<double>("dt_accuracy")) {}

void MultigridGravityModule::setup(State& s) {
  metrics_.cycles_coarse =
      s.declare_metric("gravity.cycles_coarse", "multigrid cycles on the coarse cubical box in the last solve");
  metrics_.cycles_fine = s.declare_metric("gravity.cycles_fine", "multigrid cycles on the snug fine box in the last solve");
  metrics_.work_sweeps =
      s.declare_metric("gravity.work_sweeps", "work of the last solve in equivalent fine-grid sweeps (ML91: ~8)");
  metrics_.H = s.declare_metric("gravity.H", "fine cell width H of the last solve (code length)");
  metrics_.fine_cells = s.declare_metric("gravity.fine_cells", "fine-grid cells of the last solve");
  metrics_.coarse_vertices =
      s.declare_metric("gravity.coarse_vertices", "vertices per axis of the coarse cube in the last solve");
  metrics_.outliers = s.declare_metric("gravity.outliers", "particles coupled by direct summation instead of the grid");
  metrics_.converged =
      s.declare_metric("gravity.converged", "1 if both grids met the stopping rule in the last solve, else 0");
  metrics_.warm = s.declare_metric("gravity.warm",
                                   "how the last fine solve started: 0 from the coarse solution alone, 1 plus the last "
                                   "detail, 2 plus the last two extrapolated in time (warm_start)");
  metrics_.seconds = s.declare_metric("gravity.seconds", "wall time of the last multigrid gravity evaluation [s]");
  metrics_.dt = s.declare_metric(gravity_dt_metric, gravity_dt_metric_doc);
  // The geometry of both boxes (share/scripts/cf_multigrid_boxes.py draws them over the particles).
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const std::string a = axes[k];
    metrics_.fine_origin[k] = s.declare_metric("gravity.fine_" + a + "0", "fine box origin, " + a + " (code length)");
    metrics_.fine_n[k] = s.declare_metric("gravity.fine_n" + a, "fine box vertices along " + a);
    metrics_.coarse_origin[k] =
        s.declare_metric("gravity.coarse_" + a + "0", "coarse cube origin, " + a + " (code length)");
  }
}

void MultigridGravityModule::accelerations(State& s) {
  Particles& p = s.particles;
  gravity_.set_time(s.time());  // the warm start extrapolates its first guess in time
  massive_.gather(p);  // every massive particle of every type (gas only: the gas arrays themselves)
  const std::size_t n = massive_.n;
  if (n == 0) return;
  gx_.resize(n);
  gy_.resize(n);
  gz_.resize(n);
  active_.gather(s);
  if (world().distributed())
    solve_distributed(s);
  else if (p.sinks().size() == 0)
    solve_all(s);
  else
    solve_with_sinks(s);
  report(s);
}

void MultigridGravityModule::solve_all(State& s) {
  Particles& p = s.particles;
  const std::size_t n = massive_.n;
  const double *gx = gx_.data(), *gy = gy_.data(), *gz = gz_.data();
  if (active_.all()) {
    last_ = gravity_.compute(n, massive_.x, massive_.y, massive_.z, massive_.m, massive_.h, 1.0 /* G, code units */,
                             gx_.data(), gy_.data(), gz_.data(), massive_.phi);
    double *ax = massive_.ax, *ay = massive_.ay, *az = massive_.az;
    const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) {
      ax[i] += gx[i];
      ay[i] += gy[i];
      az[i] += gz[i];
    }
    massive_.scatter(p);
  } else {  // individual time steps: the same solve, a and phi for the active particles only
    phi_.resize(n);
    last_ = gravity_.compute(n, massive_.x, massive_.y, massive_.z, massive_.m, massive_.h, 1.0 /* G, code units */,
                             gx_.data(), gy_.data(), gz_.data(), phi_.data(), active_.mask());
    active_.add_gravity(massive_, p, gx, gy, gz, phi_.data());
  }
  // The time step of gravity_time_step.hpp over every massive particle with ε = H: the grid's
  // resolution length, since mass assignment and interpolation spread each particle with the M4
  // kernel of h = H, as `direct` does with its ε (docs/physics/gravity.md §4). Individual time
  // steps: each particle's value from its own last evaluation (with the H of that solve).
  steps_.record(s, active_, gx, gy, gz, nullptr, last_.H);
  if (active_.all())
    dt_limit_ = gravity_time_step(dt_accuracy_, max_acceleration_over_softening(n, gx, gy, gz, nullptr, last_.H));
  else
    dt_limit_ = steps_.dt_limit(dt_accuracy_);
}

// Several ranks (docs/mpi.md §3): the solve of a one-rank run on every rank's particles, gathered in
// its order, so that the grid, its box and every particle's field are those of that run; each rank
// interpolates to its own (active) particles only (the mask; the replicated sinks on every rank, which
// in the gathered order lie together as on one rank) and keeps their field.
void MultigridGravityModule::solve_distributed(State& s) {
  Particles& p = s.particles;
  const std::size_t n = massive_.n;
  all_.gather(p, massive_, massive_.h);
  all_.active_rows(active_.mask(), all_mask_, all_rows_);
  for (auto* v : {&all_gx_, &all_gy_, &all_gz_, &all_phi_, &all_eps_}) v->assign(all_.n, 0.0);
  const Source all{all_.n, all_.x.data(), all_.y.data(), all_.z.data(), all_.m.data(), all_.length.data(),
                   all_mask_.data()};
  const std::size_t ns = p.sinks().size();
  if (ns == 0) {
    last_ = gravity_.compute(all.n, all.x, all.y, all.z, all.m, all.h, 1.0 /* G, code units */, all_gx_.data(),
                             all_gy_.data(), all_gz_.data(), all_phi_.data(), all.mask);
  } else {
    const std::size_t k0 = gravity_active::massive_offsets(p)[static_cast<std::size_t>(ParticleType::Sink)];
    const auto before = static_cast<std::size_t>(world().sum(static_cast<long long>(k0)));  // the types before the sinks
    field_with_sinks(s, all, before, before + ns, k0, all_gx_.data(), all_gy_.data(), all_gz_.data(), all_phi_.data(),
                     all_eps_.data());
  }
  all_.pick(all_gx_.data(), gx_.data());
  all_.pick(all_gy_.data(), gy_.data());
  all_.pick(all_gz_.data(), gz_.data());
  phi_.resize(n);
  all_.pick(all_phi_.data(), phi_.data());
  eps_.resize(n);
  if (ns == 0) std::fill(eps_.begin(), eps_.end(), last_.H);
  else all_.pick(all_eps_.data(), eps_.data());
  finish_solve(s);
}

// The grid holds every massive particle but the sinks (massive order: the types before the sinks,
// then those after them); the sinks are coupled to it and to each other directly.
void MultigridGravityModule::solve_with_sinks(State& s) {
  const std::size_t n = massive_.n;
  const std::size_t k0 = gravity_active::massive_offsets(s.particles)[static_cast<std::size_t>(ParticleType::Sink)];
  phi_.resize(n);
  eps_.resize(n);
  const Source mine{n, massive_.x, massive_.y, massive_.z, massive_.m, massive_.h, active_.mask()};
  field_with_sinks(s, mine, k0, k0 + s.particles.sinks().size(), k0, gx_.data(), gy_.data(), gz_.data(), phi_.data(),
                   eps_.data());
  finish_solve(s);
}

// The field of src's particles, [k0, k1) the sinks: the others on the grid, the sinks coupled to it
// and to each other directly; g, phi and each entry's time-step length (H on the grid, the sink's
// own length) for src's active entries. local_k0: where the sinks start in this rank's massive order.
void MultigridGravityModule::field_with_sinks(State& s, const Source& src, std::size_t k0, std::size_t k1,
                                              std::size_t local_k0, double* gx, double* gy, double* gz, double* phi,
                                              double* eps) {
  const std::size_t n = src.n;
  const std::size_t ns = k1 - k0, ng = n - ns;
  for (auto* v : {&grid_x_, &grid_y_, &grid_z_, &grid_m_, &grid_h_, &grid_gx_, &grid_gy_, &grid_gz_, &grid_phi_})
    v->resize(ng);
  const std::uint8_t* mask = src.mask;
  if (mask) grid_active_.resize(ng);
  for (std::size_t k = 0, i = 0; k < n; ++k) {
    if (k == k0) k = k1;
    if (k == n) break;
    grid_x_[i] = src.x[k], grid_y_[i] = src.y[k], grid_z_[i] = src.z[k];
    grid_m_[i] = src.m[k], grid_h_[i] = src.h[k];
    if (mask) grid_active_[i] = mask[k];
    ++i;
  }
  if (ng > 0) {
    last_ = gravity_.compute(ng, grid_x_.data(), grid_y_.data(), grid_z_.data(), grid_m_.data(), grid_h_.data(),
                             1.0 /* G, code units */, grid_gx_.data(), grid_gy_.data(), grid_gz_.data(),
                             grid_phi_.data(), mask ? grid_active_.data() : nullptr);
  } else {  // sinks alone: no grid, nothing to converge
    last_ = mg::SolveStats{};
    last_.converged = true;
  }
  // The sinks' softening lengths: their own h (h = 0: the cell width H of this solve), from this
  // rank's copy of the sinks (every rank holds them all).
  sink_eps_.resize(ns);
  const gravity_active::TypeSoftening lengths =
      gravity_active::type_softening(massive_, local_k0, local_k0 + ns, last_.H, "multigrid", sink_eps_.data());
  if (lengths.defaulted && !warned_defaulted_ && s.log) {
    s.log->warn(gravity_active::defaulted_softening_message(massive_, local_k0, local_k0 + ns, "multigrid",
                                                            "the fine cell width H of each solve"));
    warned_defaulted_ = true;
  }
  for (auto* v : {&sink_gx_, &sink_gy_, &sink_gz_, &sink_phi_}) v->resize(ns);
  const mg::PointMasses grid{grid_x_.data(), grid_y_.data(), grid_z_.data(), grid_m_.data(), ng};
  const mg::PointMasses sinks{src.x + k0, src.y + k0, src.z + k0, src.m + k0, ns};
  const auto t0 = std::chrono::steady_clock::now();
  sink_coupling_.compute(grid, sinks, sink_eps_.data(), 1.0 /* G */, grid_gx_.data(), grid_gy_.data(),
                         grid_gz_.data(), grid_phi_.data(), sink_gx_.data(), sink_gy_.data(), sink_gz_.data(),
                         sink_phi_.data());
  // Its time counts with the direct sums (t_direct, like the outliers') and in gravity.seconds.
  const double t_sinks = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  last_.t_direct += t_sinks;
  last_.t_total += t_sinks;
  // Back in src's order; ε of the time step: H on the grid, the sink's own length for a sink.
  for (std::size_t k = 0; k < n; ++k) {
    const bool sink = k >= k0 && k < k1;
    const std::size_t i = sink ? k - k0 : (k < k0 ? k : k - ns);
    gx[k] = sink ? sink_gx_[i] : grid_gx_[i];
    gy[k] = sink ? sink_gy_[i] : grid_gy_[i];
    gz[k] = sink ? sink_gz_[i] : grid_gz_[i];
    phi[k] = sink ? sink_phi_[i] : grid_phi_[i];
    eps[k] = sink ? sink_eps_[i] : last_.H;
  }
}

// After a solve with the sinks or on several ranks: g, phi and each particle's time-step length in
// gx_, gy_, gz_, phi_, eps_ (this rank's massive order) into the active particles, and the step.
void MultigridGravityModule::finish_solve(State& s) {
  const std::size_t n = massive_.n;
  active_.add_gravity(massive_, s.particles, gx_.data(), gy_.data(), gz_.data(), phi_.data());
  steps_.record(s, active_, gx_.data(), gy_.data(), gz_.data(), eps_.data(), last_.H);
  if (active_.all())
    dt_limit_ = gravity_time_step(dt_accuracy_,
                                  max_acceleration_over_softening(n, gx_.data(), gy_.data(), gz_.data(), eps_.data(), 0));
  else
    dt_limit_ = steps_.dt_limit(dt_accuracy_);
  dt_limit_ = world().min(dt_limit_);  // over every rank's particles
}

void MultigridGravityModule::report(State& s) {
  s.set_metric(metrics_.dt, dt_limit_);
  ++solves_;
  sum_work_ += last_.work_fine_sweeps;
  sum_time_ += last_.t_total;
  sum_cycles_ += last_.fine_cycles;
  s.set_metric(metrics_.cycles_coarse, last_.coarse_cycles);
  s.set_metric(metrics_.cycles_fine, last_.fine_cycles);
  s.set_metric(metrics_.work_sweeps, last_.work_fine_sweeps);
  s.set_metric(metrics_.H, last_.H);
  s.set_metric(metrics_.fine_cells, static_cast<double>(last_.fine_cells));
  s.set_metric(metrics_.coarse_vertices, last_.coarse_n);
  s.set_metric(metrics_.outliers, static_cast<double>(last_.outliers));
  s.set_metric(metrics_.converged, last_.converged ? 1.0 : 0.0);
  s.set_metric(metrics_.warm, static_cast<double>(last_.warm));
  s.set_metric(metrics_.seconds, last_.t_total);
  const double fine_origin[3] = {last_.x0, last_.y0, last_.z0};
  const double fine_n[3] = {static_cast<double>(last_.nx), static_cast<double>(last_.ny), static_cast<double>(last_.nz)};
  const double coarse_origin[3] = {last_.cx0, last_.cy0, last_.cz0};
  for (int k = 0; k < 3; ++k) {
    s.set_metric(metrics_.fine_origin[k], fine_origin[k]);
    s.set_metric(metrics_.fine_n[k], fine_n[k]);
    s.set_metric(metrics_.coarse_origin[k], coarse_origin[k]);
  }
  if (!last_.converged) {
    ++unconverged_;
    if (s.log && unconverged_ <= 10)
      s.log->warn("gravity multigrid: step " + std::to_string(s.step()) + ": no convergence in " +
                  std::to_string(settings().max_cycles) + " cycles (last change / tolerance: coarse " +
                  fmt("%.3g", last_.coarse_change) + ", fine " + fmt("%.3g", last_.fine_change) + ")");
  }
}

double MultigridGravityModule::dt_limit(const State&) const { return dt_limit_; }

void MultigridGravityModule::dt_limits(const State& s, ParticleType type, double* limit) const {
  steps_.lower(s, type, dt_accuracy_, dt_limit_, limit);
}

void MultigridGravityModule::finish(State& s) {
  if (!s.log || solves_ == 0) return;
  const double k = static_cast<double>(solves_);
  s.log->info("gravity multigrid: " + std::to_string(solves_) + " solves, mean " + fmt("%.2f", sum_cycles_ / k) +
              " fine cycles, " + fmt("%.1f", sum_work_ / k) + " fine-sweep equivalents, " + fmt("%.4f", sum_time_ / k) +
              " s per solve; last grid " + std::to_string(last_.nx) + "x" + std::to_string(last_.ny) + "x" +
              std::to_string(last_.nz) + ", H = " + fmt("%.4g", last_.H) +
              (unconverged_ ? ", " + std::to_string(unconverged_) + " unconverged solves" : std::string()));
}

namespace {

// The fields of the last solve's statistics, by name, for the checkpoint record.
template <class Stats>
auto solve_integers(Stats& st) {
  return std::array<std::pair<const char*, decltype(&st.fine_cells)>, 2>{{{"last.fine_cells", &st.fine_cells},
                                                                          {"last.coarse_cells", &st.coarse_cells}}};
}
template <class Stats>
auto solve_ints(Stats& st) {
  return std::array<std::pair<const char*, decltype(&st.nx)>, 6>{{{"last.coarse_cycles", &st.coarse_cycles},
                                                                   {"last.fine_cycles", &st.fine_cycles},
                                                                   {"last.nx", &st.nx},
                                                                   {"last.ny", &st.ny},
                                                                   {"last.nz", &st.nz},
                                                                   {"last.coarse_n", &st.coarse_n}}};
}
// The warm start's grids, by name (Warm: MultigridGravity::WarmState, const or not).
template <class Warm>
auto warm_grids(Warm& w) {
  return std::array<std::pair<const char*, decltype(&w.detail)>, 4>{{{"warm.detail", &w.detail},
                                                                     {"warm.previous", &w.previous},
                                                                     {"warm.coarse", &w.coarse},
                                                                     {"warm.coarse_previous", &w.coarse_previous}}};
}
template <class Stats>
auto solve_reals(Stats& st) {
  return std::array<std::pair<const char*, decltype(&st.H)>, 18>{{{"last.coarse_work", &st.coarse_work},
                                                                   {"last.fine_work", &st.fine_work},
                                                                   {"last.work_fine_sweeps", &st.work_fine_sweeps},
                                                                   {"last.coarse_change", &st.coarse_change},
                                                                   {"last.fine_change", &st.fine_change},
                                                                   {"last.H", &st.H},
                                                                   {"last.x0", &st.x0},
                                                                   {"last.y0", &st.y0},
                                                                   {"last.z0", &st.z0},
                                                                   {"last.cx0", &st.cx0},
                                                                   {"last.cy0", &st.cy0},
                                                                   {"last.cz0", &st.cz0},
                                                                   {"wall_clock.last_t_setup", &st.t_setup},
                                                                   {"wall_clock.last_t_coarse", &st.t_coarse},
                                                                   {"wall_clock.last_t_fine", &st.t_fine},
                                                                   {"wall_clock.last_t_forces", &st.t_forces},
                                                                   {"wall_clock.last_t_direct", &st.t_direct},
                                                                   {"wall_clock.last_t_total", &st.t_total}}};
}

}  // namespace

// Checkpoints: the warm start's last two details and coarse solutions with their lattices and
// times (the next solve starts from them, README "Warm start"), the run's solve counters and sums (finish's summary, the cap on convergence warnings),
// the last solve's statistics with both boxes' geometry (last_stats()) and its time-step limit
// (read by dt_limit at the start of the next step); timings are named wall_clock.*
// (docs/design.md). The accelerations kept beside the limit are scratch. Individual time steps:
// each particle's criterion for dt_limits.
void MultigridGravityModule::save_state(ModuleState& record) const {
  record.put("solves", solves_);
  record.put("unconverged", unconverged_);
  record.put("sum_work", sum_work_);
  record.put("wall_clock.sum_time", sum_time_);
  record.put("sum_cycles", sum_cycles_);
  record.put("dt_limit", dt_limit_);
  for (const auto& [key, v] : solve_integers(last_)) record.put(key, *v);
  for (const auto& [key, v] : solve_ints(last_)) record.put(key, *v);
  for (const auto& [key, v] : solve_reals(last_)) record.put(key, *v);
  record.put("last.converged", last_.converged);
  record.put("last.outliers", static_cast<long long>(last_.outliers));
  record.put("last.warm", last_.warm);  // int
  // warm_start: the next solve starts from these details, so they are part of the state.
  const mg::MultigridGravity::WarmState& w = gravity_.warm_state();
  for (const auto& [name, d] : warm_grids(w)) {
    const std::string k = name;
    record.put(k + ".H", d->H);
    record.put(k + ".origin", std::vector<double>{d->x0, d->y0, d->z0});
    record.put(k + ".vertices", std::vector<long long>{d->nx, d->ny, d->nz});
    record.put(k, d->v);
  }
  record.put("warm.time", w.time);
  record.put("warm.previous_time", w.previous_time);
  steps_.save(record);
}

void MultigridGravityModule::restore_state(const ModuleState& record) {
  solves_ = record.integer("solves");
  unconverged_ = record.integer("unconverged");
  sum_work_ = record.real("sum_work");
  sum_time_ = record.real("wall_clock.sum_time");
  sum_cycles_ = record.real("sum_cycles");
  dt_limit_ = record.real("dt_limit");
  for (const auto& [key, v] : solve_integers(last_)) *v = record.integer(key);
  for (const auto& [key, v] : solve_ints(last_)) *v = static_cast<int>(record.integer(key));
  for (const auto& [key, v] : solve_reals(last_)) *v = record.real(key);
  last_.converged = record.flag("last.converged");
  last_.outliers = static_cast<std::size_t>(record.integer("last.outliers"));
  last_.warm = record.has("last.warm") ? static_cast<int>(record.integer("last.warm")) : 0;
  mg::MultigridGravity::WarmState w;
  if (record.has("warm.detail")) {  // checkpoints before the warm start have none: the next solve starts cold
    for (const auto& [name, d] : warm_grids(w)) {
      const std::string k = name;
      const auto& o = record.reals(k + ".origin");
      const auto& n = record.integers(k + ".vertices");
      if (o.size() != 3 || n.size() != 3) throw Error("multigrid: checkpoint record " + k + " malformed");
      d->H = record.real(k + ".H");
      d->x0 = o[0];
      d->y0 = o[1];
      d->z0 = o[2];
      d->nx = static_cast<int>(n[0]);
      d->ny = static_cast<int>(n[1]);
      d->nz = static_cast<int>(n[2]);
      d->v = record.reals(k);
      if (d->v.size() != d->size()) throw Error("multigrid: checkpoint record " + k + " has the wrong size");
    }
    w.time = record.real("warm.time");
    w.previous_time = record.real("warm.previous_time");
  }
  gravity_.set_warm_state(w);
  steps_.restore(record);
}

}  // namespace cloudfall::plugins
