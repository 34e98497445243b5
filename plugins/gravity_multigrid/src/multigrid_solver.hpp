// Multigrid solution of the Mehrstellen Poisson problem (M1) with Dirichlet boundary values (ML91 §6;
// Monaghan & Varnas 1988; Brandt 1977). Correction scheme:
//
//   cycle(l):  ν₁ coloured Gauss–Seidel sweeps on L_l u_l = f_l;
//              r_l = f_l − L_l u_l;  f_{l+1} = FW(r_l);  u_{l+1} = 0 (zero boundary);
//              γ times cycle(l+1)   (γ = 1: V-cycle, γ = 2: W-cycle);
//              u_l += P(u_{l+1});  ν₂ sweeps.
//   coarsest:  coloured SOR sweeps until the change drops by 1e-3 (or below the level's tolerance).
//
// Each coarser level is the Mehrstellen operator rediscretised at twice the cell width. Full multigrid
// (FMG) restricts f and injects the boundary values to every level, solves the coarsest, and works upwards
// with a tricubic interpolation and one cycle per level. Iteration stops (ML91 §6) when the maximum change
// of u on the finest level in one cycle is below `tol_change` (the caller passes 1e-5 × 4πGρ_max H²).
//
// Work is counted in equivalent finest-grid sweeps: each smoothing sweep or residual evaluation on level l
// costs N_l / N_0 (N the vertex count), so a V(2,1) cycle costs about (3 + 1) × 8/7 ≈ 4.6.
#pragma once

#include <vector>

#include "grid3d.hpp"

namespace cloudfall::mg {

struct MultigridParams {
  int levels = 4;         // number of grids (ML91: four)
  int pre_sweeps = 2;     // ν₁
  int post_sweeps = 1;    // ν₂
  int gamma = 1;          // 1 = V-cycle, 2 = W-cycle
  int max_cycles = 40;
  int min_cycles = 1;     // at least this many cycles before the stopping rule may stop
  int coarsest_max_sweeps = 2000;
  bool last_sweep_change = false;  // stopping rule on the last post-smoothing sweep's change, not the cycle's
};

struct MultigridStats {
  int cycles = 0;           // cycles on the top level (FMG counts as its cycles on the top level)
  double work = 0.0;        // equivalent top-level sweeps (smoothing + residual evaluations)
  double last_change = 0.0; // max |Δu| in the last cycle
  bool converged = false;
};

class MultigridSolver {
 public:
  // Vertex counts of the top level must be of the form 2^(levels-1) m + 1 with m ≥ 1 on every axis.
  static bool admissible(int n, int levels);

  // u: boundary values (Dirichlet) and starting guess on the top level, overwritten by the solution.
  // f: right side of (M1) on the top level (boundary entries ignored).
  MultigridStats solve(Grid3D& u, const Grid3D& f, double tol_change, const MultigridParams& p);

  // Full multigrid start followed by cycles to the tolerance. u's boundary values are used; its interior
  // is overwritten.
  MultigridStats solve_fmg(Grid3D& u, const Grid3D& f, double tol_change, const MultigridParams& p);

 private:
  struct Level {
    Grid3D u, f, r;
  };
  std::vector<Level> lv_;
  Grid3D prev_, tmp1_, tmp2_;
  double work_ = 0.0;     // in vertex-sweeps, divided by N_0 at the end
  double last_sweep_ = 0.0;  // max |Δu| of the last smoothing sweep on the top level
  int top_ = 0;

  void build(const Grid3D& top, int levels);
  void cycle(int l, const MultigridParams& p);
  void coarsest(int l, const MultigridParams& p);
  double run_cycles(double tol_change, const MultigridParams& p, MultigridStats& st);
};

}  // namespace cloudfall::mg
