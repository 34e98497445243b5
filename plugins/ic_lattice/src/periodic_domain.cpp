#include "periodic_domain.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace cloudfall::lattice_ic {

bool parse_periodic_axes(const std::string& text, std::array<bool, 3>& axes) {
  axes = {false, false, false};
  if (text.empty() || text == "none") return true;
  for (char c : text) {
    const int a = c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1;
    if (a < 0 || axes[a]) return false;
    axes[a] = true;
  }
  return true;
}

std::string merge_domain(const Particles& existing, const std::array<bool, 3>& axes, const Vec3& lo,
                         const Vec3& hi, Domain& merged) {
  static const char* axis_name[3] = {"x", "y", "z"};
  const std::vector<double>* coords[3] = {&existing.x, &existing.y, &existing.z};
  Domain d = existing.domain;
  std::ostringstream msg;
  for (int a = 0; a < 3; ++a) {
    const double tol = 1e-12 * std::max({1.0, std::abs(lo[a]), std::abs(hi[a])});
    auto same = [&](double u, double v) { return std::abs(u - v) <= tol; };
    if (axes[a] && !d.periodic[a]) {
      for (double c : *coords[a])
        if (c < lo[a] - tol || c > hi[a] + tol) {
          msg << "periodic along " << axis_name[a] << " over [" << lo[a] << ", " << hi[a]
              << "], but an earlier section has a particle at " << axis_name[a] << " = " << c;
          return msg.str();
        }
      d.periodic[a] = true, d.lo[a] = lo[a], d.hi[a] = hi[a];
    } else if (axes[a] && d.periodic[a]) {
      if (same(lo[a], d.lo[a]) && same(hi[a], d.hi[a])) continue;
      if (same(lo[a], d.hi[a])) {
        d.hi[a] = hi[a];
      } else if (same(hi[a], d.lo[a])) {
        d.lo[a] = lo[a];
      } else {
        msg << "periodic along " << axis_name[a] << " over [" << lo[a] << ", " << hi[a]
            << "], which neither equals nor abuts the periodic extent [" << d.lo[a] << ", " << d.hi[a]
            << "] of an earlier section";
        return msg.str();
      }
    } else if (!axes[a] && d.periodic[a] && (lo[a] < d.lo[a] - tol || hi[a] > d.hi[a] + tol)) {
      msg << "the box extends along " << axis_name[a] << " beyond the periodic extent [" << d.lo[a] << ", "
          << d.hi[a] << "] of an earlier section";
      return msg.str();
    }
  }
  merged = d;
  return "";
}

}  // namespace cloudfall::lattice_ic
