#include "box_lattice.hpp"

#include <algorithm>
#include <cmath>

namespace cloudfall::lattice_ic {

std::size_t BoxLattice::count() const {
  return static_cast<std::size_t>(points_per_cell() * cells[0] * cells[1] * cells[2]);
}

Vec3 BoxLattice::spacing() const {
  const Vec3 size = hi - lo;
  return Vec3(size.x() / cells[0], size.y() / cells[1], size.z() / cells[2]);
}

double BoxLattice::volume() const { return (hi - lo).prod(); }

std::vector<Vec3> BoxLattice::points() const {
  const Vec3 a = spacing();
  std::vector<Vec3> pts;
  pts.reserve(count());
  const double first = type == LatticeType::Bcc ? 0.25 : 0.5;
  for (int s = 0; s < points_per_cell(); ++s) {
    const double f = first + 0.5 * s;
    for (long long k = 0; k < cells[2]; ++k)
      for (long long j = 0; j < cells[1]; ++j)
        for (long long i = 0; i < cells[0]; ++i)
          pts.emplace_back(lo.x() + (i + f) * a.x(), lo.y() + (j + f) * a.y(), lo.z() + (k + f) * a.z());
  }
  return pts;
}

BoxLattice lattice_with_spacing(LatticeType type, const Vec3& lo, const Vec3& hi, double spacing) {
  BoxLattice l;
  l.type = type, l.lo = lo, l.hi = hi;
  for (int d = 0; d < 3; ++d) l.cells[d] = std::max(1LL, std::llround((hi[d] - lo[d]) / spacing));
  return l;
}

BoxLattice lattice_with_count(LatticeType type, const Vec3& lo, const Vec3& hi, std::size_t target) {
  const double ppc = type == LatticeType::Bcc ? 2.0 : 1.0;
  const double spacing = std::cbrt(ppc * (hi - lo).prod() / static_cast<double>(target));
  return lattice_with_spacing(type, lo, hi, spacing);
}

}  // namespace cloudfall::lattice_ic
