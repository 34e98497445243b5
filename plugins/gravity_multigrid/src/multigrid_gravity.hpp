// Self-gravity of a particle set by the two-box multigrid scheme of Monaghan & Lattanzio (1991, §6).
//
//  1. A coarse cubical box, cell 2H, placed symmetrically around the matter. Masses assigned with the M4
//     B-spline of width 2H (mass_assignment.hpp, A1); surface potential from the multipole expansion about
//     the centre of mass (multipole.hpp, MP1); Poisson's equation in the Mehrstellen form (mehrstellen.hpp,
//     M1) solved by full multigrid + cycles (multigrid_solver.hpp) to max|Δφ| < tol × 4πGρ_max (2H)².
//  2. A fine rectangular box, cell H, fitting snugly around the matter (at least `min_vertices` vertices on
//     every axis, `margin_cells` cells between the matter and each face). Its boundary values and first
//     guess are the coarse solution interpolated tricubically (grid_transfer.hpp); masses assigned with width
//     H; multigrid cycles to max|Δφ| < tol × 4πGρ_max H².
//  3. Grid accelerations by fourth-order central differences g = −(φ₋₂ − 8φ₋₁ + 8φ₊₁ − φ₊₂)/(12H), and both
//     g and φ interpolated to the particles with the assignment weights (A1).
//
// Our additions (parameters; see README): `deconvolve` — the B-spline assignment and interpolation each
// smooth the field by an O(H²) amount (exp(−k²H²/6) per axis), which would spoil the fourth-order scheme;
// a separable five-point filter S applied to ρ before the solve and to φ after it cancels the kernel's
// second and fourth cumulants (mehrstellen.hpp), keeping the particle–grid–particle operator symmetric
// (S is self-adjoint), so the self-force still vanishes. `multipole_order` defaults to 12 with the moments
// taken from the coarse grid's vertex masses (cheap for any N), and the cube is made `coarse_box_ratio`
// times wider than the matter so that the series converges on its faces.
//
// Particles farther than `outlier_factor` × r₉₀ from the median centre (at most `max_outliers` of them) are
// left off the grid and coupled to everything by direct summation, so that one escaping particle does not
// stretch the box.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "grid3d.hpp"
#include "mass_assignment.hpp"
#include "multigrid_solver.hpp"
#include "multipole.hpp"

namespace cloudfall::mg {

struct Settings {
  enum class Sizing { cell_budget, cell_width_over_h, cells_across, cell_width };
  Sizing sizing = Sizing::cell_budget;
  long long cell_budget = 80000;   // fine cells (ML91: ~80,000)
  double cell_width_over_h = 1.0;  // H = this × median h (ML91: H may go up to 2h)
  int cells_across = 64;           // fine cells along the longest axis, margins included
  double cell_width = 0.0;         // H in length units
  int levels = 4;                  // multigrid grids (ML91: four)
  int multipole_order = 12;        // l_max of the coarse box's boundary expansion (≥ 2)
  bool multipole_from_particles = false;  // moments from the particles instead of the coarse grid's masses
  double coarse_box_ratio = 1.25;  // coarse cube half-side ≥ this × the matter's radius about the centre of mass
  int min_vertices = 17;           // on every axis (ML91: 17)
  int margin_cells = 5;            // fine cells between the matter and each face of the fine box (≥ 5; ≥ 4 if deconvolve < 2)
  int coarse_padding = 0;          // extra coarse cells around the fine box inside the coarse cube
  double tolerance = 1e-5;         // stopping rule: max|Δφ| < tolerance × 4πGρ_max H²
  double coarse_tolerance = 1e-2;  // the coarse cube's: max|Δφ| < coarse_tolerance × 4πGρ_max (2H)²
  bool last_sweep_change = true;   // the stopping rule measures the change of the last sweep (else of the whole cycle)
  // Warm start: start the fine solve from the coarse solution plus the previous solve's fine detail
  // (its solution less its coarse first guess), interpolated onto the new lattice. With regrid > 0
  // the fine lattice is also kept from one solve to the next while its H is within [H, (1 + regrid) H]
  // of a fresh sizing and the matter fits it, the box moving in whole cells (the detail shifted).
  bool warm_start = true;
  double regrid = 0.0;
  int max_cycles = 40;
  int pre_sweeps = 2, post_sweeps = 1;
  int gamma = 1;                   // 1 V-cycle, 2 W-cycle
  int deconvolve = 2;              // B-spline deconvolution filter S on ρ and φ: 0 off, 1 three-point, 2 five-point
  bool subtract_self_potential = true;  // remove each particle's own grid potential from phi (self_potential.hpp)
  bool accumulate = false;         // add to ax, ay, az instead of overwriting them (phi is always written)
  double outlier_factor = 8.0;     // distance (in r₉₀) beyond which particles are treated directly
  int max_outliers = 64;           // 0 disables the outlier treatment
  long long max_cells = 1LL << 27;  // refuse to allocate more fine cells than this
  bool cubic_fine_box = false;     // make the fine box a cube too (the pre-1991 scheme; for comparison)
};

struct SolveStats {
  int coarse_cycles = 0, fine_cycles = 0;
  double coarse_work = 0.0, fine_work = 0.0;  // in sweeps of the grid concerned
  double work_fine_sweeps = 0.0;              // total, in equivalent fine-grid sweeps
  bool converged = false;
  double coarse_change = 0.0, fine_change = 0.0;  // last cycle's max|Δφ| over the tolerance (< 1 if converged)
  int nx = 0, ny = 0, nz = 0;                 // fine vertices
  int coarse_n = 0;                           // coarse cube vertices per axis
  double H = 0.0;
  double x0 = 0.0, y0 = 0.0, z0 = 0.0;        // fine box origin
  double cx0 = 0.0, cy0 = 0.0, cz0 = 0.0;     // coarse cube origin
  long long fine_cells = 0, coarse_cells = 0;
  std::size_t outliers = 0;
  int warm = 0;  // the fine solve's start: 0 cold, 1 the last detail, 2 extrapolated from the last two
  double t_setup = 0, t_coarse = 0, t_fine = 0, t_forces = 0, t_direct = 0, t_total = 0;  // seconds
};

class MultigridGravity {
 public:
  explicit MultigridGravity(const Settings& s = Settings());
  const Settings& settings() const { return s_; }

  // Accelerations (ax, ay, az; overwritten, or added to if settings().accumulate) and potential phi of n
  // particles. h may be null unless sizing = cell_width_over_h (it also softens the outliers' direct terms).
  // With `active` (n entries; individual time steps) the solve is the same (every particle's mass on
  // the grid) and only the particles with active[i] != 0 get a and phi (the others' are not written).
  SolveStats compute(std::size_t n, const double* x, const double* y, const double* z, const double* m,
                     const double* h, double G, double* ax, double* ay, double* az, double* phi,
                     const std::uint8_t* active = nullptr);

  // The fine grid's potential (after the solve, before the sharpening filter) and its geometry.
  const Grid3D& fine_potential() const { return phi_f_; }
  const Grid3D& coarse_potential() const { return phi_c_; }

  // The warm start's memory (Settings::warm_start): the last two fine solutions less their coarse
  // first guesses (the details) and the last two coarse solutions, on their lattices, and the times
  // they were solved at (empty before the first solve). A checkpoint saves it and a resume gives it back, so that the continued run is the
  // same bit for bit.
  struct WarmState {
    Grid3D detail, previous, coarse, coarse_previous;
    double time = std::numeric_limits<double>::quiet_NaN(), previous_time = std::numeric_limits<double>::quiet_NaN();
  };
  const WarmState& warm_state() const { return warm_; }
  void set_warm_state(const WarmState& w) { warm_ = w; }
  // The time of the next solve (code units), for the warm start's extrapolation; unknown (NaN) by
  // default, which starts from the last detail alone.
  void set_time(double t) { time_ = t; }

 private:
  Settings s_;
  MassAssigner assigner_;
  MultigridSolver coarse_solver_, fine_solver_;
  Multipole multipole_;
  Grid3D rho_c_, rhs_c_, phi_c_, rho_f_, rhs_f_, phi_f_, phis_, tmp1_, tmp2_;
  Grid3D guess_, tmp3_, tmp4_;
  WarmState warm_;
  double time_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> field4_;
  std::vector<std::uint32_t> inner_, outer_;
  std::vector<double> scratch_;

  // dst's interior += last, extrapolated in time with before (both interpolated onto dst); returns
  // 0 (nothing usable), 1 (last alone) or 2 (extrapolated): SolveStats::warm.
  int add_extrapolated(Grid3D& dst, const Grid3D& last, const Grid3D& before);
  void select_outliers(std::size_t n, const double* x, const double* y, const double* z);
  void direct_outliers(std::size_t n, const double* x, const double* y, const double* z, const double* m,
                       const double* h, double G, double* ax, double* ay, double* az, double* phi,
                       const std::uint8_t* active);
};

// Check settings; throws std::invalid_argument naming the offending field.
void validate(const Settings& s);

}  // namespace cloudfall::mg
