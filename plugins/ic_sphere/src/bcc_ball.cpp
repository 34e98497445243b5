#include "bcc_ball.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <cloudfall/units.hpp>

namespace cloudfall::sphere_ic {
namespace {

// Two squared distances closer than this (relative) belong to one shell: symmetric points of an
// offset lattice differ only by rounding.
constexpr double shell_tolerance = 1e-12;

// Lattice points (unit spacing) within `rho` of the origin, sorted by distance.
std::vector<Vec3> unit_lattice_sorted(double rho, const Vec3& offset) {
  const int n = static_cast<int>(std::ceil(rho)) + 2;
  std::vector<Vec3> pts;
  const double rho2 = rho * rho;
  for (int s = 0; s < 2; ++s)
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        for (int k = -n; k <= n; ++k) {
          const Vec3 p = Vec3(i, j, k) + 0.5 * s * Vec3(1, 1, 1) + offset;
          if (p.squaredNorm() <= rho2) pts.push_back(p);
        }
  std::stable_sort(pts.begin(), pts.end(),
                   [](const Vec3& a, const Vec3& b) { return a.squaredNorm() < b.squaredNorm(); });
  return pts;
}

bool same_shell(double r2a, double r2b) { return r2b - r2a <= shell_tolerance * std::max(r2b, 1.0); }

}  // namespace

BccBall bcc_ball_with_count(std::size_t target, double radius, const Vec3& offset) {
  // A ball of lattice radius rho holds about 2 (4π/3) rho³ points (two per unit cube).
  const double rho_target = std::cbrt(3.0 * static_cast<double>(target) / (8.0 * constants::pi));
  const std::vector<Vec3> pts = unit_lattice_sorted(1.5 * rho_target + 3.0, offset);
  std::vector<double> r2(pts.size());
  std::transform(pts.begin(), pts.end(), r2.begin(), [](const Vec3& p) { return p.squaredNorm(); });
  // Shell boundaries k: the first k points end a shell (r2[k-1] and r2[k] are different shells).
  auto is_boundary = [&](std::size_t k) { return k >= 1 && k < pts.size() && !same_shell(r2[k - 1], r2[k]); };
  std::size_t below = std::min(target, pts.size() - 1), above = std::max<std::size_t>(target, 1);
  while (below > 1 && !is_boundary(below)) --below;
  while (above < pts.size() - 1 && !is_boundary(above)) ++above;
  const std::size_t k = (target - below <= above - target && is_boundary(below)) ? below : above;
  const double rho = 0.5 * (std::sqrt(r2[k - 1]) + std::sqrt(r2[k]));
  BccBall ball;
  ball.spacing = radius / rho;
  ball.points.reserve(k);
  for (std::size_t i = 0; i < k; ++i) ball.points.push_back(pts[i] * ball.spacing);
  return ball;
}

BccBall bcc_ball_with_spacing(double spacing, double radius, const Vec3& offset) {
  const double rho = radius / spacing;
  const std::vector<Vec3> pts = unit_lattice_sorted(rho * (1 + shell_tolerance), offset);
  BccBall ball;
  ball.spacing = spacing;
  for (const Vec3& p : pts) ball.points.push_back(p * spacing);
  return ball;
}

BccBall bcc_shell(double spacing, double r_in, double r_out) {
  BccBall shell;
  shell.spacing = spacing;
  for (const Vec3& p : unit_lattice_sorted(r_out / spacing * (1 + shell_tolerance), Vec3::Zero())) {
    const Vec3 q = p * spacing;  // the cut on the final coordinates: none at or inside r_in
    if (q.norm() > r_in) shell.points.push_back(q);
  }
  return shell;
}

void perturb_m2(std::vector<Vec3>& points, double amplitude) {
  if (amplitude == 0.0) return;
  const double A = amplitude;
  for (Vec3& p : points) {
    const double R = std::hypot(p.x(), p.y());
    if (R == 0.0) continue;
    const double phi = std::atan2(p.y(), p.x());
    // Newton on g(q) = q + (A/2) sin 2q - phi, g' = 1 + A cos 2q >= 1 - A > 0: monotonic, one root.
    double q = phi;
    for (int it = 0; it < 50; ++it) {
      const double step = (q + 0.5 * A * std::sin(2 * q) - phi) / (1 + A * std::cos(2 * q));
      q -= step;
      if (std::abs(step) < 1e-15) break;
    }
    p.x() = R * std::cos(q);
    p.y() = R * std::sin(q);
  }
}

void stretch_to_inverse_r(std::vector<Vec3>& points, double radius) {
  for (Vec3& p : points) {
    const double ru = p.norm();
    if (ru > 0.0) p *= std::sqrt(ru / radius);  // r / r_u = (r_u / R)^(1/2)
  }
}

}  // namespace cloudfall::sphere_ic
