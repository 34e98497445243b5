// The cubic spline of ML91 sec. 2: normalisation, continuity, derivatives.
#include <catch2/catch.hpp>
#include <cmath>

#include "kernel.hpp"

using cloudfall::sph::CubicSpline;

namespace {
// Composite Simpson rule on [a, b] with n (even) intervals.
template <class F>
double simpson(F f, double a, double b, int n) {
  const double dx = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * dx);
  return s * dx / 3.0;
}
}  // namespace

TEST_CASE("kernel: integral of W over space is 1 in 1D 2D and 3D", "[kernel]") {
  const double h = 0.37;
  for (int d = 1; d <= 3; ++d) {
    CubicSpline W(d);
    const double pi = cloudfall::constants::pi;
    auto shell = [&](double r) {
      const double area = d == 3 ? 4.0 * pi * r * r : d == 2 ? 2.0 * pi * r : 2.0;
      return area * W.w(r, h);
    };
    // Integrate each polynomial piece separately ([0,h], [h,2h]): the integrands are polynomials of
    // degree <= 5, for which Simpson's error with 2000 intervals is ~1e-14, far below the 1e-6 asked.
    const double integral = simpson(shell, 0.0, h, 2000) + simpson(shell, h, 2.0 * h, 2000);
    INFO("dimensions " << d << ": integral " << integral);
    CHECK(std::abs(integral - 1.0) < 1e-6);
  }
}

TEST_CASE("kernel: Cartesian lattice sum of W dV is 1 in 3D", "[kernel]") {
  // An independent check of the 3D normalisation: midpoint sum on a grid of spacing h/20. The
  // kernel is C2 with compact support, so the sum converges faster than O(dx^2); the measured
  // error at h/20 is ~1e-8, well inside 1e-6.
  const double h = 1.0, dx = h / 20.0;
  CubicSpline W(3);
  double sum = 0;
  const int n = static_cast<int>(2.0 * h / dx) + 1;
  for (int i = -n; i < n; ++i)
    for (int j = -n; j < n; ++j)
      for (int k = -n; k < n; ++k) {
        const double x = (i + 0.5) * dx, y = (j + 0.5) * dx, z = (k + 0.5) * dx;
        sum += W.w(std::sqrt(x * x + y * y + z * z), h);
      }
  sum *= dx * dx * dx;
  INFO("lattice sum " << sum);
  CHECK(std::abs(sum - 1.0) < 1e-6);
}

TEST_CASE("kernel: matches the paper's form and vanishes beyond 2h", "[kernel]") {
  CubicSpline W(3);
  const double pi = cloudfall::constants::pi, h = 0.8;
  for (double v = 0.0; v < 2.0; v += 0.01) {
    // ML91: h^3 W = (3/2pi)(2/3 - v^2 + v^3/2) for v < 1, (1/4pi)(2 - v)^3 for 1 <= v <= 2.
    const double paper = v < 1 ? 1.5 / pi * (2.0 / 3.0 - v * v + 0.5 * v * v * v) : 0.25 / pi * std::pow(2.0 - v, 3);
    CHECK(W.w(v * h, h) * h * h * h == Approx(paper).margin(1e-15));  // same polynomial, round-off only
  }
  CHECK(W.w(2.0 * h, h) == 0.0);
  CHECK(W.w(2.5 * h, h) == 0.0);
  CHECK(W.dw_dr(2.0 * h, h) == 0.0);
  // Continuity of W and dW/dr at v = 1 (both pieces evaluated on either side).
  CHECK(CubicSpline::f(1.0 - 1e-12) == Approx(CubicSpline::f(1.0)).margin(1e-11));
  CHECK(CubicSpline::df(1.0 - 1e-12) == Approx(CubicSpline::df(1.0)).margin(1e-11));
}

TEST_CASE("kernel: dW/dr and grad W and dW/dh agree with finite differences", "[kernel]") {
  // Central differences with step 1e-5 h: truncation error ~ (1e-5)^2 |W'''| ~ 1e-10 and round-off
  // ~ 1e-16 |W| / 1e-5 ~ 1e-11 (relative to the kernel's scale 1/h^3); tolerance 1e-7 of max|W'|.
  const double h = 0.6, delta = 1e-5 * h;
  for (int d = 1; d <= 3; ++d) {
    CubicSpline W(d);
    const double scale = std::abs(W.dw_dr(2.0 / 3.0 * h, h));  // |W'| is largest at v = 2/3
    for (double v = 0.013; v < 1.99; v += 0.0371) {
      if (std::abs(v - 1.0) < 1e-3) continue;  // W'' jumps at v = 1: one-sided pieces differ
      const double r = v * h;
      const double fd_r = (W.w(r + delta, h) - W.w(r - delta, h)) / (2 * delta);
      const double fd_h = (W.w(r, h + delta) - W.w(r, h - delta)) / (2 * delta);
      INFO("d " << d << " v " << v);
      CHECK(std::abs(W.dw_dr(r, h) - fd_r) < 1e-7 * scale);
      CHECK(std::abs(W.gradient_factor(r, h) * r - W.dw_dr(r, h)) < 1e-12 * scale);
      CHECK(std::abs(W.dw_dh(r, h) - fd_h) < 1e-7 * scale);
    }
  }
}
