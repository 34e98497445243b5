#include "self_potential.hpp"

#include <algorithm>
#include <cmath>

#include "grid3d.hpp"
#include "mass_assignment.hpp"
#include "mehrstellen.hpp"
#include "multigrid_solver.hpp"

namespace cloudfall::mg {

SelfPotential::SelfPotential(int deconvolve) {
  // Γ: response to a unit vertex mass at the centre of a 49³ box, H = G = 1, exact −1/r on the faces.
  constexpr int n = 49, c = n / 2;
  Grid3D rho, rhs, phi, tmp;
  rho.resize(n, n, n);
  rho(c, c, c) = 1.0;  // mass 1 at one vertex: density 1/H³
  b_spline_sharpen(rho, tmp, deconvolve);
  mehrstellen_rhs(rho, 4.0 * M_PI, rhs);
  phi.like(rho);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (phi.on_boundary(i, j, k)) phi(i, j, k) = -1.0 / std::sqrt(double((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c)));
  MultigridSolver solver;
  MultigridParams p;
  solver.solve_fmg(phi, rhs, 1e-12, p);
  b_spline_sharpen(phi, tmp, deconvolve);
  // Γ(d) for d ∈ [−3, 3]³
  double gamma[7][7][7];
  for (int a = -3; a <= 3; ++a)
    for (int b = -3; b <= 3; ++b)
      for (int d = -3; d <= 3; ++d) gamma[a + 3][b + 3][d + 3] = phi(c + a, c + b, c + d);
  table_.assign(kN * kN * kN, 0.0);
  for (int k = 0; k < kN; ++k)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) {
        const double t[3] = {0.5 * i / (kN - 1), 0.5 * j / (kN - 1), 0.5 * k / (kN - 1)};
        double w[3][4];
        for (int ax = 0; ax < 3; ++ax) bspline_weights(1.0 + t[ax], w[ax]);  // vertices 0..3 around s = 1 + t
        double s = 0.0;
        for (int a1 = 0; a1 < 4; ++a1)
          for (int b1 = 0; b1 < 4; ++b1)
            for (int c1 = 0; c1 < 4; ++c1) {
              const double w1 = w[0][a1] * w[1][b1] * w[2][c1];
              for (int a2 = 0; a2 < 4; ++a2)
                for (int b2 = 0; b2 < 4; ++b2)
                  for (int c2 = 0; c2 < 4; ++c2)
                    s += w1 * w[0][a2] * w[1][b2] * w[2][c2] * gamma[a1 - a2 + 3][b1 - b2 + 3][c1 - c2 + 3];
            }
        table_[i + kN * (j + kN * k)] = -s;
      }
}

double SelfPotential::K(double tx, double ty, double tz) const {
  // fold onto [0, ½] (K(t) = K(1 − t) by symmetry), then trilinear interpolation
  auto fold = [](double t, int& i0, double& f) {
    t = std::min(t, 1.0 - t);
    const double u = std::clamp(t, 0.0, 0.5) * 2.0 * (kN - 1);
    i0 = std::min(static_cast<int>(u), kN - 2);
    f = u - i0;
  };
  int i, j, k;
  double fx, fy, fz;
  fold(tx, i, fx);
  fold(ty, j, fy);
  fold(tz, k, fz);
  auto T = [&](int a, int b, int c) { return table_[(i + a) + kN * ((j + b) + kN * (k + c))]; };
  const double c00 = T(0, 0, 0) * (1 - fx) + T(1, 0, 0) * fx, c10 = T(0, 1, 0) * (1 - fx) + T(1, 1, 0) * fx;
  const double c01 = T(0, 0, 1) * (1 - fx) + T(1, 0, 1) * fx, c11 = T(0, 1, 1) * (1 - fx) + T(1, 1, 1) * fx;
  const double c0 = c00 * (1 - fy) + c10 * fy, c1 = c01 * (1 - fy) + c11 * fy;
  return c0 * (1 - fz) + c1 * fz;
}

const SelfPotential& self_potential_table(int deconvolve) {
  static const SelfPotential t0(0), t1(1), t2(2);  // built on first call, thread-safe (C++11 statics)
  return deconvolve <= 0 ? t0 : (deconvolve == 1 ? t1 : t2);
}

}  // namespace cloudfall::mg
