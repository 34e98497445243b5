#include "enclosed_mass.hpp"

#include <algorithm>
#include <numeric>

namespace example {

std::vector<double> lagrangian_radii(const std::vector<double>& radius, const std::vector<double>& mass,
                                     const std::vector<double>& fractions) {
  std::vector<std::size_t> order(radius.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return radius[a] < radius[b]; });
  const double total = std::accumulate(mass.begin(), mass.end(), 0.0);
  std::vector<double> out;
  for (double f : fractions) {
    double enclosed = 0, r = 0;
    for (std::size_t i : order) {
      enclosed += mass[i];
      r = radius[i];
      if (enclosed >= f * total * (1 - 1e-12)) break;
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace example
