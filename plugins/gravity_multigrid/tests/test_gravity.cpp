// Particle-level tests of MultigridGravity (ML91 §6): analytic fields (uniform sphere, Plummer sphere,
// Maclaurin disk), snug vs cubical fine box, the binary test, direct summation, momentum conservation,
// degenerate configurations and thread-count independence. G = 1 throughout.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "../src/multigrid_gravity.hpp"
#include "test_helpers.hpp"

using namespace cloudfall::mg;
using namespace mgtest;

namespace {

Field run(MultigridGravity& g, const Particles& p, SolveStats* st_out = nullptr, const char* label = nullptr) {
  Field f(p.size());
  const SolveStats st = g.compute(p.size(), p.x.data(), p.y.data(), p.z.data(), p.m.data(),
                                  p.h.empty() ? nullptr : p.h.data(), 1.0, f.ax.data(), f.ay.data(), f.az.data(),
                                  f.phi.data());
  if (label)
    std::printf("%s: fine %dx%dx%d (H = %.4g, %lld cells), coarse %d^3; cycles coarse %d fine %d; work %.2f fine "
                "sweeps; %.3f s\n",
                label, st.nx, st.ny, st.nz, st.H, st.fine_cells, st.coarse_n, st.coarse_cycles, st.fine_cycles,
                st.work_fine_sweeps, st.t_total);
  if (st_out) *st_out = st;
  return f;
}

double rel_force_err(const Field& f, std::size_t i, double gx, double gy, double gz) {
  const double d = std::sqrt((f.ax[i] - gx) * (f.ax[i] - gx) + (f.ay[i] - gy) * (f.ay[i] - gy) + (f.az[i] - gz) * (f.az[i] - gz));
  return d / std::sqrt(gx * gx + gy * gy + gz * gz);
}

// Σ m a relative to Σ m |a| (exactly 0 for an exactly antisymmetric pair force).
double momentum_ratio(const Particles& p, const Field& f) {
  double sx = 0, sy = 0, sz = 0, sa = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    sx += p.m[i] * f.ax[i];
    sy += p.m[i] * f.ay[i];
    sz += p.m[i] * f.az[i];
    sa += p.m[i] * std::sqrt(f.ax[i] * f.ax[i] + f.ay[i] * f.ay[i] + f.az[i] * f.az[i]);
  }
  return std::sqrt(sx * sx + sy * sy + sz * sz) / sa;
}

}  // namespace

TEST_CASE("uniform bcc sphere against the analytic field", "[gravity][sphere]") {
  const Particles p = bcc_sphere(32000, 1.0, 1.0);
  // Defaults (80,000-cell budget, 4 levels), but keep each particle's own smoothed contribution in φ: the
  // continuum potential includes the (infinitesimal) local mass; without it φ is lower by G m K/H ≈ 6e-4.
  Settings s;
  s.subtract_self_potential = false;
  MultigridGravity g(s);
  SolveStats st;
  const Field f = run(g, p, &st, "uniform bcc sphere N=32k");
  std::vector<double> ef_in, ef_all, ep_in;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
    // g = −GM r/R³ inside (docs/physics/gravity.md §3), φ = −GM(3R² − r²)/(2R³)
    const double e = rel_force_err(f, i, -p.x[i], -p.y[i], -p.z[i]);
    ef_all.push_back(e);
    if (r < 0.8 && r > 0.05) {
      ef_in.push_back(e);
      ep_in.push_back(std::abs(f.phi[i] + 0.5 * (3 - r * r)) / (0.5 * (3 - r * r)));
    }
  }
  const ErrStats a = stats(ef_all), b = stats(ef_in), c = stats(ep_in);
  report("relative force error, all particles", a);
  report("relative force error, 0.05 < r < 0.8", b);
  report("relative potential error, 0.05 < r < 0.8", c);
  std::printf("  momentum |sum m a| / sum m|a| = %.2e\n", momentum_ratio(p, f));
  CHECK(st.converged);
  CHECK(st.fine_cells <= 80000);
  // Interior: the lattice is locally symmetric, so the only errors are the grid's; the surface step is
  // smoothed over ~2H, which dominates the tail of the all-particle distribution (H ≈ 0.06 R).
  CHECK(b.median < 2e-3);
  CHECK(b.p99 < 1e-2);
  CHECK(a.median < 5e-3);
  CHECK(a.p99 < 0.1);
  CHECK(c.median < 2e-3);
}

TEST_CASE("quiet Plummer sphere against the analytic field", "[gravity][plummer]") {
  const double a = 0.2, rt = 3 * a;  // truncated at three scale radii
  const Particles p = quiet_plummer(32000, a, rt, 1.0);
  Settings s;
  s.subtract_self_potential = false;  // compare φ with the continuum (see the uniform-sphere test)
  MultigridGravity g(s);
  SolveStats st;
  const Field f = run(g, p, &st, "quiet Plummer N=32k, rt = 3a");
  std::vector<double> ef, ep;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
    if (r < 1e-9 || r > 0.9 * rt) continue;  // the truncation edge is a density step, like the sphere's surface
    const double gr = plummer_gr(r, a, 1.0, 1.0);
    ef.push_back(rel_force_err(f, i, gr * p.x[i] / r, gr * p.y[i] / r, gr * p.z[i] / r));
    const double ph = plummer_phi(r, a, rt, 1.0, 1.0);
    ep.push_back(std::abs(f.phi[i] - ph) / std::abs(ph));
  }
  const ErrStats sf = stats(ef), sp = stats(ep);
  report("relative force error, r < 0.9 rt", sf);
  report("relative potential error, r < 0.9 rt", sp);
  CHECK(st.converged);
  // Benchmark goal of the issue: median below 1e-3 (measured 9.8e-4). The sample itself limits this: direct
  // summation over the same particles differs from the analytic field by a median 1.25e-3 (the radially
  // stretched lattice is not perfectly quiet; the grid's smoothing averages some of that noise away). The
  // tail (p99 1.1e-2) is at the truncation edge (a density step at rt, smoothed over ~2H) and in the core
  // where H = 0.19 a.
  CHECK(sf.median < 1e-3);
  CHECK(sf.p99 < 1.5e-2);
  CHECK(sp.median < 1e-3);
}

TEST_CASE("Maclaurin disk: radial force is Omega^2 r, snug box beats a cubical one", "[gravity][disk]") {
  const Particles p = quiet_maclaurin(20000, 1.0, 1.0);
  const double omega2 = 3.0 * M_PI / 4.0;  // docs/physics/gravity.md §3
  auto radial_errors = [&](const Field& f) {
    std::vector<double> e;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double r = std::hypot(p.x[i], p.y[i]);
      if (r < 0.1 || r > 0.8) continue;
      const double gr = (f.ax[i] * p.x[i] + f.ay[i] * p.y[i]) / r;
      e.push_back(std::abs(-gr - omega2 * r) / (omega2 * r));
    }
    return stats(e);
  };
  MultigridGravity snug;
  Settings cs;
  cs.cubic_fine_box = true;
  MultigridGravity cube(cs);
  SolveStats s1, s2;
  const Field f1 = run(snug, p, &s1, "Maclaurin disk N=20k, snug box  ");
  const Field f2 = run(cube, p, &s2, "Maclaurin disk N=20k, cubic box ");
  const ErrStats e1 = radial_errors(f1), e2 = radial_errors(f2);
  report("snug : |g_r + Omega^2 r| / Omega^2 r, 0.1 < r < 0.8", e1);
  report("cubic: |g_r + Omega^2 r| / Omega^2 r, 0.1 < r < 0.8", e2);
  double zmax = 0;
  for (double v : f1.az) zmax = std::max(zmax, std::abs(v));
  std::printf("  max |g_z| in the plane (should be ~0 by symmetry): %.2e; momentum ratio %.2e\n", zmax, momentum_ratio(p, f1));
  CHECK(s1.converged);
  CHECK(s2.converged);
  CHECK(s1.nz >= 17);
  CHECK(s1.fine_cells <= 80000);
  CHECK(s2.fine_cells <= 80000);
  CHECK(s1.H < s2.H);
  // The disk is infinitely thin: the grid sees it thickened to the kernel width ~H, which weakens the
  // in-plane radial force by O(H/R) (measured 1.3e-2 at H = 0.037 and 2.4e-2 at H = 0.066: the error is
  // linear in H, the continuum limit of a smoothed sheet, not a solver error). Hold the snug box to 2e-2 and
  // to at most 0.7 of the cubical box's error at the same cell budget (measured 0.55).
  CHECK(e1.median < 2e-2);
  CHECK(e1.median < 0.7 * e2.median);
  CHECK(momentum_ratio(p, f1) < 1e-6);
}

namespace {

// Total force on each of two clumps, relative to the exact mutual force (direct sum over cross pairs).
struct BinaryResult {
  double e1, e2, mom;
  SolveStats st;
};

BinaryResult binary(const Settings& s, double rc, const char* label) {
  // Two bcc clumps of radius rc and masses 0.6 and 0.4, 1 apart along a tilted axis.
  Particles p;
  const Particles c = bcc_sphere(400, rc, 1.0);
  const double ux = 0.8, uy = 0.5, uz = std::sqrt(1 - ux * ux - uy * uy);
  const std::size_t n1 = c.size();
  for (std::size_t i = 0; i < n1; ++i) p.add(c.x[i] - 0.4 * ux, c.y[i] - 0.4 * uy, c.z[i] - 0.4 * uz, 0.6 / n1);
  for (std::size_t i = 0; i < n1; ++i) p.add(c.x[i] + 0.6 * ux, c.y[i] + 0.6 * uy, c.z[i] + 0.6 * uz, 0.4 / n1);
  double Fx = 0, Fy = 0, Fz = 0;
  for (std::size_t i = 0; i < n1; ++i)
    for (std::size_t j = n1; j < 2 * n1; ++j) {
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
      const double r2 = dx * dx + dy * dy + dz * dz, f = p.m[i] * p.m[j] / (r2 * std::sqrt(r2));
      Fx += f * dx;
      Fy += f * dy;
      Fz += f * dz;
    }
  MultigridGravity g(s);
  BinaryResult r{};
  const Field f = run(g, p, &r.st, label);
  double F1[3] = {0, 0, 0}, F2[3] = {0, 0, 0};
  for (std::size_t i = 0; i < 2 * n1; ++i) {
    double* F = i < n1 ? F1 : F2;
    F[0] += p.m[i] * f.ax[i];
    F[1] += p.m[i] * f.ay[i];
    F[2] += p.m[i] * f.az[i];
  }
  const double Fn = std::sqrt(Fx * Fx + Fy * Fy + Fz * Fz);
  r.e1 = std::sqrt((F1[0] - Fx) * (F1[0] - Fx) + (F1[1] - Fy) * (F1[1] - Fy) + (F1[2] - Fz) * (F1[2] - Fz)) / Fn;
  r.e2 = std::sqrt((F2[0] + Fx) * (F2[0] + Fx) + (F2[1] + Fy) * (F2[1] + Fy) + (F2[2] + Fz) * (F2[2] + Fz)) / Fn;
  r.mom = std::sqrt((F1[0] + F2[0]) * (F1[0] + F2[0]) + (F1[1] + F2[1]) * (F1[1] + F2[1]) + (F1[2] + F2[2]) * (F1[2] + F2[2])) / Fn;
  std::printf("  clump 1: relative force error %.2e; clump 2: %.2e; |F1 + F2|/|F| = %.2e (ML91: 2e-5)\n", r.e1, r.e2, r.mom);
  return r;
}

}  // namespace

TEST_CASE("binary system: force between two compact clumps", "[gravity][binary]") {
  // The binary is the severe test of the boundary treatment: each clump's own steep potential meets the
  // fine box's faces, whose values come from the coarse (2H) solution, and any relative error ε there
  // shows up multiplied by (self-field / mutual field) ~ (d/margin)². Clumps of radius 0.1 (4-5 cells).
  Settings wide;
  wide.margin_cells = 12;  // faces 12 cells from the matter
  const BinaryResult a = binary(wide, 0.1, "binary clumps r=0.1, margin 12");
  CHECK(a.st.converged);
  // ML91 report typical errors of 2e-5; measured 1.5e-5 / 6e-6: hold to 5e-5.
  CHECK(a.e1 < 5e-5);
  CHECK(a.e2 < 5e-5);
  CHECK(a.mom < 5e-5);
  const BinaryResult b = binary(Settings(), 0.1, "binary clumps r=0.1, default margin 5");
  // With the default snug margin the boundary error dominates: measured 1.5e-3; hold to 5e-3.
  CHECK(b.e1 < 5e-3);
  CHECK(b.e2 < 5e-3);
  const BinaryResult c = binary(wide, 0.03, "binary clumps r=0.03 (about one cell), margin 12");
  // Clumps smaller than the kernel: measured 2e-4; hold to 1e-3.
  CHECK(c.e1 < 1e-3);
  CHECK(c.e2 < 1e-3);
}

TEST_CASE("against direct summation: random sphere and bcc sphere", "[gravity][direct]") {
  {
    Particles p = random_sphere(8000, 1.0, 1.0, 42);
    MultigridGravity g;
    SolveStats st;
    const Field f = run(g, p, &st, "random sphere N=8k");
    // Direct reference softened with ε = H: the grid's B-spline smoothing length is ~H, and the
    // unsoftened near-neighbour forces of a random set are not resolvable by any grid.
    const Field d = direct(p, 1.0, st.H);
    std::vector<double> e;
    for (std::size_t i = 0; i < p.size(); ++i) e.push_back(rel_force_err(f, i, d.ax[i], d.ay[i], d.az[i]));
    const ErrStats s = stats(e);
    report("random sphere: relative force error vs direct (eps = H)", s);
    std::printf("  momentum ratio %.2e\n", momentum_ratio(p, f));
    // Random sampling leaves a few neighbours inside each particle's smoothing volume (~H³ holds ~2 of the
    // 8000), each contributing ~5% of the mean force; the grid's kernel (B-spline with deconvolution) and
    // the Plummer reference treat them differently, so percent-level differences are a property of the
    // comparison, not of the solver (measured median 5.7e-2, p99 2.0e-1).
    CHECK(s.median < 0.1);
    CHECK(s.p99 < 0.4);
    CHECK(momentum_ratio(p, f) < 1e-3);
  }
  {
    Particles p = bcc_sphere(16000, 1.0, 1.0);
    MultigridGravity g;
    SolveStats st;
    const Field f = run(g, p, &st, "bcc sphere N=16k");
    const Field d = direct(p, 1.0, 0.0);
    std::vector<double> e;
    for (std::size_t i = 0; i < p.size(); ++i) e.push_back(rel_force_err(f, i, d.ax[i], d.ay[i], d.az[i]));
    const ErrStats s = stats(e);
    report("bcc sphere: relative force error vs unsoftened direct", s);
    std::printf("  momentum ratio %.2e\n", momentum_ratio(p, f));
    // Benchmark goal: median below 1e-2 against direct on a uniform bcc sphere.
    CHECK(s.median < 1e-2);
    CHECK(momentum_ratio(p, f) < 1e-3);
  }
}

TEST_CASE("degenerate configurations", "[gravity][degenerate]") {
  SECTION("a single particle: no self-force") {
    Particles p;
    p.add(0.3, -0.2, 0.1, 2.0);
    MultigridGravity g;
    SolveStats st;
    const Field f = run(g, p, &st);
    std::printf("single particle: grid %dx%dx%d, |a| = %.2e, phi = %.3e\n", st.nx, st.ny, st.nz,
                std::sqrt(f.ax[0] * f.ax[0] + f.ay[0] * f.ay[0] + f.az[0] * f.az[0]), f.phi[0]);
    CHECK(st.nx >= 17);
    CHECK(std::abs(f.ax[0]) + std::abs(f.ay[0]) + std::abs(f.az[0]) < 1e-6);
    // its own grid potential (−1.99 G m/H = −3.98 here) is subtracted; what is left (3e-5) is the 17³ box's
    // boundary, 8 cells away, where the coarse solution differs slightly from the fine grid's own
    CHECK(std::abs(f.phi[0]) < 2e-4);
  }
  SECTION("two particles: phi holds the other's potential only") {
    Particles p;
    p.add(0.0, 0.0, 0.0, 1.0);
    p.add(0.6, 0.3, -0.2, 0.5);
    // Point masses next to the fine box's faces are the binary test's hard case (README, known limits):
    // with the default 5-cell margin φ is off by several per cent; use a 12-cell margin here.
    Settings wide;
    wide.margin_cells = 12;
    MultigridGravity g(wide);
    SolveStats st;
    const Field f = run(g, p, &st);
    const double d = std::sqrt(0.36 + 0.09 + 0.04);
    std::printf("two particles (H = %.3f): phi = %.6f, %.6f; exact %.6f, %.6f\n", st.H, f.phi[0], f.phi[1], -0.5 / d, -1.0 / d);
    // 0.7 apart, point masses: measured errors below; hold to 2e-3.
    CHECK(f.phi[0] == Approx(-0.5 / d).epsilon(2e-3));
    CHECK(f.phi[1] == Approx(-1.0 / d).epsilon(2e-3));
    Settings keep = wide;
    keep.subtract_self_potential = false;
    MultigridGravity g2(keep);
    const Field f2 = run(g2, p);
    // the self-potential is G m K/H with K between 1.64 (cell centre) and 1.99 (vertex)
    const double K0 = (f.phi[0] - f2.phi[0]) * st.H / 1.0, K1 = (f.phi[1] - f2.phi[1]) * st.H / 0.5;
    std::printf("  self-potential factors K = %.4f, %.4f\n", K0, K1);
    CHECK(K0 > 1.6);
    CHECK(K0 < 2.0);
    CHECK(K1 > 1.6);
    CHECK(K1 < 2.0);
  }
  SECTION("particles at one point, with h = 0 (no hydro yet)") {
    Particles p;
    for (int i = 0; i < 3; ++i) p.add(1.0, 2.0, 3.0, 1.0);
    p.h.assign(3, 0.0);
    MultigridGravity g;
    SolveStats st;
    const Field f = run(g, p, &st);
    CHECK(st.H == 1.0);
    CHECK(std::abs(f.ax[0]) < 1e-9);
    CHECK(std::isfinite(f.phi[0]));
  }
  SECTION("a flat disk gets at least 17 vertices across its thickness") {
    const Particles p = quiet_maclaurin(2000, 1.0, 1.0);
    MultigridGravity g;
    SolveStats st;
    run(g, p, &st);
    CHECK(st.nz >= 17);
    CHECK(st.converged);
  }
  SECTION("a far-away lone particle does not stretch the grid") {
    Particles p = bcc_sphere(8000, 1.0, 1.0);
    MultigridGravity g0;
    const Field f0 = run(g0, p);  // the sphere alone
    const double mfar = 1e-3, dfar = 1000.0;
    p.add(dfar, 0.0, 0.0, mfar);
    MultigridGravity g;
    SolveStats st;
    const Field f = run(g, p, &st, "bcc sphere + lone particle at 1000 R");
    const std::size_t lone = p.size() - 1;
    // lone particle: attracted by the sphere, −GM/d²
    const double e_lone = std::abs(f.ax[lone] + 1.0 / (dfar * dfar)) * dfar * dfar;
    // sphere particles: the sphere's own field plus the lone particle's tidal-free pull G mfar/d²
    double emax = 0;
    for (std::size_t i = 0; i < lone; ++i) {
      const double gx = f0.ax[i] + mfar / (dfar * dfar);
      emax = std::max(emax, rel_force_err(f, i, gx, f0.ay[i], f0.az[i]));
    }
    std::printf("  outliers %zu, lone particle relative force error %.2e, sphere max change %.2e\n", st.outliers,
                e_lone, emax);
    CHECK(st.outliers == 1);
    CHECK(st.nx <= 41);
    CHECK(e_lone < 1e-6);
    CHECK(emax < 1e-5);  // the lone particle's pull is 1e-9 of the sphere's field; its tide ~1e-12
  }
}

TEST_CASE("results do not depend on the thread count", "[gravity][determinism]") {
  const Particles p = random_sphere(20000, 1.0, 1.0, 7);
  MultigridGravity g1, g2;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const Field f1 = run(g1, p);
  omp_set_num_threads(std::max(2, saved));
  const Field f2 = run(g2, p);
  omp_set_num_threads(saved);
  bool same = true;
  for (std::size_t i = 0; i < p.size(); ++i)
    same = same && f1.ax[i] == f2.ax[i] && f1.ay[i] == f2.ay[i] && f1.az[i] == f2.az[i] && f1.phi[i] == f2.phi[i];
  CHECK(same);
}

// The warm start (Settings::warm_start): each fine solve starts from the coarse solution plus the
// previous solve's detail, interpolated onto the new lattice (regrid 0, the default) or shifted by
// whole cells on a kept one (regrid > 0). What it may change is the iteration error only: against a
// module with the same lattice history solved to a 1e-10 tolerance, the forces agree far below the
// scheme's own error against direct summation.
TEST_CASE("warm start: fewer cycles, forces within the iteration error; a kept lattice moves in whole cells",
          "[gravity][warm]") {
  for (const double regrid : {0.0, 0.1}) {
    Particles p = random_sphere(20000, 1.0, 1.0, 11);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    std::vector<double> v(3 * p.size());
    for (double& x : v) x = U(rng);
    Settings warm_settings;
    warm_settings.regrid = regrid;
    Settings tight = warm_settings;
    tight.tolerance = tight.coarse_tolerance = 1e-10;
    tight.max_cycles = 200;
    Settings cold = warm_settings;
    cold.warm_start = false;
    MultigridGravity g(warm_settings), ref(tight), gc(cold);
    SolveStats first, prev;
    double worst_median = 0, worst_max = 0;
    int warm = 0, kept = 0, extrapolated = 0, cycles = 0, cold_cycles = 0;
    for (int n = 0; n < 8; ++n) {
      SolveStats st, sr, sc;
      g.set_time(0.01 * n);  // equal steps: the detail is extrapolated from the third solve on
      ref.set_time(0.01 * n);
      const Field f = run(g, p, &st);
      const Field fr = run(ref, p, &sr);
      run(gc, p, &sc);
      if (n == 0) first = st;
      // The same lattice decisions (they do not depend on the tolerance): the same H and origin.
      REQUIRE(st.H == sr.H);
      REQUIRE(st.x0 == sr.x0);
      REQUIRE(st.nx == sr.nx);
      if (n > 0) {
        warm += st.warm != 0;
        extrapolated += st.warm == 2;
        kept += st.H == prev.H;
        cycles += st.fine_cycles;
        cold_cycles += sc.fine_cycles;
        if (regrid > 0 && st.H == prev.H) {  // the kept lattice: H unchanged, the origin moved by whole cells
          CHECK(st.H == prev.H);
          for (const double d : {st.x0 - prev.x0, st.y0 - prev.y0, st.z0 - prev.z0})
            CHECK(std::abs(d / st.H - std::round(d / st.H)) < 1e-9);
        }
        if (regrid == 0.0) CHECK(st.H == sc.H);  // the paper's sizing, as without the warm start
      }
      prev = st;
      std::vector<double> e(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) e[i] = rel_force_err(f, i, fr.ax[i], fr.ay[i], fr.az[i]);
      const ErrStats es = stats(e);
      worst_median = std::max(worst_median, es.median);
      worst_max = std::max(worst_max, es.max);
      // Each particle moves by up to 0.01 H per axis and solve, and the sphere contracts by 0.2%
      // (0.03 H at its surface). (A bulk drift of 0.05 H a solve takes the gain away: the coarse
      // solution's own error pattern moves with the matter against the lattice, measured 3 cycles.)
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double d = 0.01 * st.H;
        p.x[i] = 0.998 * p.x[i] + d * v[3 * i];
        p.y[i] = 0.998 * p.y[i] + d * v[3 * i + 1];
        p.z[i] = 0.998 * p.z[i] + d * v[3 * i + 2];
      }
    }
    std::printf("warm start, regrid %.1f: %d of 7 solves warm (%d extrapolated, %d on a kept lattice), fine cycles %d "
                "(cold %d); force vs converged median %.2e max %.2e\n",
                regrid, warm, extrapolated, kept, cycles, cold_cycles, worst_median, worst_max);
    INFO("regrid " << regrid);
    CHECK(warm == 7);
    CHECK(extrapolated == 6);
    if (regrid == 0.0) CHECK(kept == 0);
    // A kept lattice: the first solve's has no slack on its tightest axis, but the contraction
    // makes room before the second (measured: all 7 kept).
    if (regrid > 0.0) CHECK(kept >= 5);
    // Measured: 16 fine cycles in 7 solves (regrid 0 and kept lattice alike), against 21 cold.
    CHECK(cycles < cold_cycles);
    CHECK(cycles <= 17);
    // Measured: median 6.1e-6, max 2.6e-5 (the cold first solve, coarse_tolerance 1e-2) -- bounds 3x
    // over, and 1000x below this random sphere's own error against direct summation (median 6e-2).
    CHECK(worst_median < 2e-5);
    CHECK(worst_max < 1e-4);
    // Solved again at the same positions and time, the warm start is nearly the converged answer:
    // one coarse cycle, and at most two fine ones (the coarse solution moves within its own, looser
    // tolerance, and the fine solve absorbs that).
    SolveStats a1, a2;
    g.set_time(1.0);
    run(g, p, &a1);
    run(g, p, &a2);  // at the same time: the last detail alone
    CHECK(a2.warm == 1);
    CHECK(a2.coarse_cycles == 1);
    CHECK(a2.fine_cycles <= 2);
  }
}

TEST_CASE("grid sizing alternatives and settings validation", "[gravity][settings]") {
  Particles p = random_sphere(4000, 1.0, 1.0, 3);
  p.h.assign(p.size(), 0.05);
  SECTION("cell width as a multiple of h") {
    Settings s;
    s.sizing = Settings::Sizing::cell_width_over_h;
    s.cell_width_over_h = 1.5;
    MultigridGravity g(s);
    SolveStats st;
    run(g, p, &st);
    CHECK(st.H == Approx(0.075));
    CHECK(st.converged);
  }
  SECTION("cells across the longest axis") {
    Settings s;
    s.sizing = Settings::Sizing::cells_across;
    s.cells_across = 48;
    MultigridGravity g(s);
    SolveStats st;
    run(g, p, &st);
    CHECK(std::max({st.nx, st.ny, st.nz}) == 49);
    CHECK((st.nx - 1) % 8 == 0);
    CHECK((st.ny - 1) % 8 == 0);
    CHECK((st.nz - 1) % 8 == 0);
  }
  SECTION("explicit cell width and five levels") {
    Settings s;
    s.sizing = Settings::Sizing::cell_width;
    s.cell_width = 0.04;
    s.levels = 5;
    MultigridGravity g(s);
    SolveStats st;
    run(g, p, &st);
    CHECK(st.H == 0.04);
    CHECK((st.nx - 1) % 16 == 0);
    CHECK(st.converged);
  }
  SECTION("invalid settings are rejected") {
    Settings s;
    s.levels = 3;
    CHECK_THROWS_AS(MultigridGravity(s), std::invalid_argument);
    Settings t;
    t.multipole_order = 1;
    CHECK_THROWS_AS(MultigridGravity(t), std::invalid_argument);
    Settings u;
    u.margin_cells = 4;  // too small for the five-point deconvolution
    CHECK_THROWS_AS(MultigridGravity(u), std::invalid_argument);
  }
}
