// The core's CellList against brute force: open and periodic boxes, radii above and below the
// cell width, boxes with fewer than three cells per axis, 1 and 2 dimensions.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cloudfall/neighbours.hpp>
#include <cmath>
#include <random>
#include <set>
#include <vector>

using cloudfall::CellList;
using cloudfall::Domain;

namespace {

struct Points {
  std::vector<double> x, y, z;
};

Points random_points(std::size_t n, const double lo[3], const double hi[3], unsigned seed) {
  std::mt19937_64 rng(seed);
  Points p;
  for (std::size_t i = 0; i < n; ++i) {
    p.x.push_back(std::uniform_real_distribution<double>(lo[0], hi[0])(rng));
    p.y.push_back(std::uniform_real_distribution<double>(lo[1], hi[1])(rng));
    p.z.push_back(std::uniform_real_distribution<double>(lo[2], hi[2])(rng));
  }
  return p;
}

double min_image(double d, bool periodic, double L) { return periodic ? d - L * std::nearbyint(d / L) : d; }

// For every point: the original indices found by the cell list equal those found by brute force,
// and the separations reported equal the minimum-image separations.
void compare_with_brute_force(const Points& p, const Domain& dom, double cell, double radius, int dims) {
  const std::size_t n = p.x.size();
  CellList cells;
  cells.build(p.x.data(), p.y.data(), p.z.data(), n, cell, dom, dims);
  REQUIRE(cells.size() == n);
  std::size_t total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::set<std::size_t> brute;
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = min_image(p.x[i] - p.x[j], dom.periodic[0], dom.length(0));
      const double dy = dims > 1 ? min_image(p.y[i] - p.y[j], dom.periodic[1], dom.length(1)) : 0.0;
      const double dz = dims > 2 ? min_image(p.z[i] - p.z[j], dom.periodic[2], dom.length(2)) : 0.0;
      if (dx * dx + dy * dy + dz * dz < radius * radius) brute.insert(j);
    }
    std::vector<std::size_t> found;
    bool separations_ok = true;
    cells.for_each_neighbour(p.x[i], p.y[i], p.z[i], radius,
                             [&](std::uint32_t k, double dx, double dy, double dz, double r2) {
                               const std::size_t j = cells.order()[k];
                               found.push_back(j);
                               const double ex = min_image(p.x[i] - p.x[j], dom.periodic[0], dom.length(0));
                               const double ey = dims > 1 ? min_image(p.y[i] - p.y[j], dom.periodic[1], dom.length(1)) : 0;
                               const double ez = dims > 2 ? min_image(p.z[i] - p.z[j], dom.periodic[2], dom.length(2)) : 0;
                               // Positions are O(1): shifted images differ from the direct
                               // difference by a few ulps of the box length.
                               separations_ok = separations_ok && std::abs(dx - ex) < 1e-12 &&
                                                std::abs(dy - ey) < 1e-12 && std::abs(dz - ez) < 1e-12 &&
                                                std::abs(r2 - (dx * dx + dy * dy + dz * dz)) < 1e-15;
                             });
    const std::set<std::size_t> found_set(found.begin(), found.end());
    INFO("point " << i << " radius " << radius << " cell " << cell << " dims " << dims);
    REQUIRE(found.size() == found_set.size());  // nobody twice
    REQUIRE(found_set == brute);
    REQUIRE(separations_ok);
    total += found.size();
  }
  CHECK(total > n);  // the test is not vacuous: points have neighbours besides themselves
}

}  // namespace

TEST_CASE("neighbours: open box equals brute force", "[neighbours]") {
  const double lo[3] = {-1, -0.5, 2}, hi[3] = {1, 0.7, 2.4};
  const Points p = random_points(1500, lo, hi, 1);
  Domain open;
  for (double radius : {0.05, 0.13, 0.4})
    for (double cell : {radius, 0.5 * radius, 2.0 * radius}) compare_with_brute_force(p, open, cell, radius, 3);
}

TEST_CASE("neighbours: periodic boxes equal brute force with minimum image", "[neighbours]") {
  const double lo[3] = {0, -1, 0.5}, hi[3] = {1, 0.5, 1.5};
  const Points p = random_points(1200, lo, hi, 2);
  Domain all, mixed;
  for (int d = 0; d < 3; ++d) {
    all.periodic[d] = true;
    all.lo[d] = lo[d];
    all.hi[d] = hi[d];
  }
  mixed = all;
  mixed.periodic[1] = false;
  for (const Domain* dom : {&all, &mixed})
    for (double radius : {0.07, 0.2, 0.45})  // 0.45: the window covers whole axes (< 3 cells)
      for (double cell : {radius, 0.4 * radius}) compare_with_brute_force(p, *dom, cell, radius, 3);
}

TEST_CASE("neighbours: points outside the periodic box are wrapped", "[neighbours]") {
  const double lo[3] = {-0.3, -0.3, -0.3}, hi[3] = {1.3, 1.3, 1.3};
  const Points p = random_points(800, lo, hi, 3);  // some beyond [0, 1)
  Domain box;
  for (int d = 0; d < 3; ++d) {
    box.periodic[d] = true;
    box.lo[d] = 0;
    box.hi[d] = 1;
  }
  compare_with_brute_force(p, box, 0.15, 0.15, 3);
}

TEST_CASE("neighbours: one and two dimensions", "[neighbours]") {
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 0};
  const Points p = random_points(600, lo, hi, 4);
  Domain box;
  box.periodic[0] = true;
  box.hi[0] = box.hi[1] = 1;
  compare_with_brute_force(p, box, 0.1, 0.1, 2);
  compare_with_brute_force(p, box, 0.02, 0.02, 1);
  compare_with_brute_force(p, Domain{}, 0.05, 0.05, 1);
}

TEST_CASE("neighbours: the sorted order is stable and cells are contiguous", "[neighbours]") {
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  const Points p = random_points(2000, lo, hi, 5);
  CellList cells;
  cells.build(p.x.data(), p.y.data(), p.z.data(), p.x.size(), 0.1, Domain{}, 3);
  std::vector<int> seen(p.x.size(), 0);
  for (std::size_t c = 0; c < cells.cell_count(); ++c) {
    for (auto k = cells.cell_begin(c); k < cells.cell_end(c); ++k) {
      REQUIRE(cells.cell_of(k) == c);
      if (k + 1 < cells.cell_end(c)) REQUIRE(cells.order()[k] < cells.order()[k + 1]);  // stable
      ++seen[cells.order()[k]];
    }
  }
  CHECK(std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; }));
  CHECK(cells.min_cell_width() >= 0.1);
}
