// Grid-level tests of the multigrid Poisson solver: fourth-order convergence of the Mehrstellen scheme,
// multigrid efficiency (cycles, work in fine sweeps), thread-count independence, transfers and multipoles.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <random>

#include "../src/grid_transfer.hpp"
#include "../src/mehrstellen.hpp"
#include "../src/multigrid_solver.hpp"
#include "../src/multipole.hpp"

using namespace cloudfall::mg;

namespace {

// Gaussian ball, G = M = 1: ρ = (2πσ²)^{-3/2} e^{−r²/2σ²},  φ = −erf(r/(√2 σ))/r  (φ(0) = −√(2/π)/σ).
double gauss_rho(double r, double s) { return std::exp(-0.5 * r * r / (s * s)) / std::pow(2.0 * M_PI * s * s, 1.5); }
double gauss_phi(double r, double s) {
  return r < 1e-12 ? -std::sqrt(2.0 / M_PI) / s : -std::erf(r / (std::sqrt(2.0) * s)) / r;
}

struct GaussResult {
  double max_err, rms_err;
  MultigridStats st;
};

// Solve on [−L, L]³ with n vertices per axis, the exact φ on the boundary; error against the exact φ.
GaussResult solve_gauss(int n, double L, double sigma, bool fmg, int gamma = 1) {
  Grid3D rho, rhs, u;
  rho.H = 2.0 * L / (n - 1);
  rho.x0 = rho.y0 = rho.z0 = -L;
  rho.resize(n, n, n);
  u.like(rho);
  double rho_max = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = -L + i * rho.H, y = -L + j * rho.H, z = -L + k * rho.H, r = std::sqrt(x * x + y * y + z * z);
        rho(i, j, k) = gauss_rho(r, sigma);
        rho_max = std::max(rho_max, rho(i, j, k));
        if (u.on_boundary(i, j, k)) u(i, j, k) = gauss_phi(r, sigma);
      }
  mehrstellen_rhs(rho, 4.0 * M_PI, rhs);
  MultigridSolver solver;
  MultigridParams p;
  p.gamma = gamma;
  const double tol = 1e-5 * 4.0 * M_PI * rho_max * rho.H * rho.H;  // ML91 §6 stopping rule
  GaussResult res{};
  res.st = fmg ? solver.solve_fmg(u, rhs, tol, p) : solver.solve(u, rhs, tol, p);
  double se = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = -L + i * rho.H, y = -L + j * rho.H, z = -L + k * rho.H, r = std::sqrt(x * x + y * y + z * z);
        const double e = std::abs(u(i, j, k) - gauss_phi(r, sigma));
        res.max_err = std::max(res.max_err, e);
        se += e * e;
      }
  res.rms_err = std::sqrt(se / static_cast<double>(u.size()));
  return res;
}

}  // namespace

TEST_CASE("Mehrstellen scheme converges at fourth order on a Gaussian ball", "[solver][convergence]") {
  const double L = 1.0, sigma = 0.25;
  std::printf("Gaussian ball, sigma = %.2f, box [-1,1]^3, exact boundary values (FMG + V(2,1)):\n", sigma);
  double prev = 0;
  std::vector<double> ratios;
  for (int n : {17, 33, 65}) {
    const GaussResult r = solve_gauss(n, L, sigma, true);
    std::printf("  n = %3d  H = %.4f  max err %.3e  rms err %.3e  cycles %d  work %.2f fine sweeps\n", n,
                2 * L / (n - 1), r.max_err, r.rms_err, r.st.cycles, r.st.work);
    CHECK(r.st.converged);
    if (prev > 0) ratios.push_back(prev / r.max_err);
    prev = r.max_err;
  }
  std::printf("  error ratios per halving: %.2f, %.2f (fourth order: 16)\n", ratios[0], ratios[1]);
  // Fourth order gives 16 per halving; on the 17-vertex grid (H = σ/2) the Gaussian is under-resolved and
  // the first ratio is not yet asymptotic, so only the finer pair is held to 16 within 25%.
  CHECK(ratios[1] > 12.0);
  CHECK(ratios[1] < 20.0);
  CHECK(ratios[0] > 8.0);
}

TEST_CASE("multigrid cost: V-cycles from zero, W-cycles, FMG", "[solver][work]") {
  const double L = 1.0, sigma = 0.25;
  const GaussResult v = solve_gauss(65, L, sigma, false, 1);
  const GaussResult w = solve_gauss(65, L, sigma, false, 2);
  const GaussResult f = solve_gauss(65, L, sigma, true, 1);
  std::printf("65^3, stopping rule 1e-5 x 4 pi G rho_max H^2:\n");
  std::printf("  V(2,1) from zero : %2d cycles, %.2f fine sweeps, max err %.3e\n", v.st.cycles, v.st.work, v.max_err);
  std::printf("  W(2,1) from zero : %2d cycles, %.2f fine sweeps, max err %.3e\n", w.st.cycles, w.st.work, w.max_err);
  std::printf("  FMG + V(2,1)     : %2d cycles, %.2f fine sweeps, max err %.3e\n", f.st.cycles, f.st.work, f.max_err);
  CHECK(v.st.converged);
  CHECK(w.st.converged);
  CHECK(f.st.converged);
  // All three must reach the discretisation error (not the iteration error): within 10% of each other.
  CHECK(std::abs(v.max_err - f.max_err) < 0.1 * f.max_err);
  CHECK(std::abs(w.max_err - f.max_err) < 0.1 * f.max_err);
  // A V(2,1) cycle costs ≈ 4.6 sweeps and reduces the error ≈ 10×: from zero, ≤ 10 cycles.
  CHECK(v.st.cycles <= 10);
  CHECK(f.st.work < v.st.work);
}

TEST_CASE("coloured Gauss-Seidel sweeps do not depend on the thread count", "[solver][determinism]") {
  Grid3D u, f;
  u.H = 0.1;
  u.resize(41, 33, 25);  // above kOmpMinPoints, so that the top level really runs in parallel
  f.like(u);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  for (double& v : f.v) v = U(rng);
  for (int k = 0; k < u.nz; ++k)
    for (int j = 0; j < u.ny; ++j)
      for (int i = 0; i < u.nx; ++i)
        if (u.on_boundary(i, j, k)) u(i, j, k) = U(rng);
  Grid3D u1 = u, u2 = u;
  MultigridSolver s1, s2;
  MultigridParams p;
  p.max_cycles = 6;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  s1.solve(u1, f, 1e-12, p);
  omp_set_num_threads(std::max(2, saved));
  s2.solve(u2, f, 1e-12, p);
  omp_set_num_threads(saved);
  bool same = true;
  for (std::size_t i = 0; i < u1.v.size(); ++i) same = same && (u1.v[i] == u2.v[i]);
  CHECK(same);
}

TEST_CASE("tricubic interpolation is exact for cubic polynomials", "[transfer]") {
  auto poly = [](double x, double y, double z) { return 1 + x - 2 * y * y + x * y * z + 0.5 * z * z * z - x * x * x; };
  Grid3D c, f, t1, t2;
  c.H = 0.2;
  c.x0 = c.y0 = c.z0 = -1.0;
  c.resize(9, 9, 9);
  for (int k = 0; k < 9; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 9; ++i) c(i, j, k) = poly(-1 + 0.2 * i, -1 + 0.2 * j, -1 + 0.2 * k);
  // fine box: vertex (0,0,0) on coarse vertex (0, 1, 2), spans to the coarse grid's far faces on x
  f.H = 0.1;
  f.resize(17, 11, 9);
  interpolate_cubic(c, 0, 1, 2, f, false, t1, t2);
  double err = 0;
  for (int k = 0; k < f.nz; ++k)
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i)
        err = std::max(err, std::abs(f(i, j, k) - poly(-1 + 0.1 * i, -0.8 + 0.1 * j, -0.6 + 0.1 * k)));
  std::printf("tricubic interpolation of a cubic: max error %.2e\n", err);
  CHECK(err < 1e-12);
}

TEST_CASE("multipole boundary potential converges with the order", "[multipole]") {
  // An off-centre, flattened clump; potential at distance 2-3 clump radii against direct summation.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> x, y, z, m;
  double cx = 0, cy = 0, cz = 0, M = 0;
  while (x.size() < 2000) {
    const double a = U(rng), b = U(rng), c = U(rng);
    if (a * a + b * b + c * c > 1) continue;
    x.push_back(0.2 + a);
    y.push_back(0.6 * b);
    z.push_back(0.2 * c);
    m.push_back(0.5 + 0.5 * std::abs(U(rng)));
    cx += m.back() * x.back();
    cy += m.back() * y.back();
    cz += m.back() * z.back();
    M += m.back();
  }
  cx /= M;
  cy /= M;
  cz /= M;
  std::printf("multipole expansion vs direct at r = 2.5 (clump radius ~1):\n");
  double prev = 1;
  for (int order : {2, 4, 8}) {
    Multipole mp;
    mp.compute(x.size(), nullptr, x.data(), y.data(), z.data(), m.data(), cx, cy, cz, order);
    double err = 0;
    for (int t = 0; t < 50; ++t) {
      double px = U(rng), py = U(rng), pz = U(rng);
      const double s = 2.5 / std::sqrt(px * px + py * py + pz * pz);
      px = cx + px * s;
      py = cy + py * s;
      pz = cz + pz * s;
      double exact = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        exact -= m[i] / std::sqrt((px - x[i]) * (px - x[i]) + (py - y[i]) * (py - y[i]) + (pz - z[i]) * (pz - z[i]));
      err = std::max(err, std::abs(-mp.potential_over_minus_G(px, py, pz) - exact) / std::abs(exact));
    }
    std::printf("  order %d: max relative error %.3e\n", order, err);
    // Each order gains about (r_clump/r)² ≈ 1/6; the quadrupole is good to ~1e-3 here.
    CHECK(err < prev);
    prev = err;
  }
  CHECK(prev < 1e-5);
}
