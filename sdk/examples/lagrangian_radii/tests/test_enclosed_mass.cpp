// The Lagrangian radii of a few points, by hand. Built out of tree with cloudfall_add_test.
#include <catch2/catch.hpp>

#include "enclosed_mass.hpp"

TEST_CASE("Lagrangian radii of equal masses at radii 1..10", "[lagrangian_radii]") {
  std::vector<double> r, m(10, 1.0);
  for (int k = 10; k >= 1; --k) r.push_back(k);  // unsorted on purpose
  const auto radii = example::lagrangian_radii(r, m, {0.1, 0.5, 0.55, 1.0});
  REQUIRE(radii.size() == 4);
  CHECK(radii[0] == 1.0);
  CHECK(radii[1] == 5.0);
  CHECK(radii[2] == 6.0);
  CHECK(radii[3] == 10.0);
}

TEST_CASE("a heavy particle moves the half-mass radius", "[lagrangian_radii]") {
  const auto radii = example::lagrangian_radii({1, 2, 3}, {1, 10, 1}, {0.5});
  CHECK(radii[0] == 2.0);
}
