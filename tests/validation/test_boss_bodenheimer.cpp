// The Boss & Bodenheimer (1979) rotating cloud with sink particles (issue 13;
// docs/validation-boss-bodenheimer.md).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "validation_support.hpp"

using namespace validation;


// configs/examples/boss_bodenheimer.yaml (10,000 particles, adaptive h, tree gravity, individual
// steps): about a minute on two idle cores (several beside other work), so labelled long.
TEST_CASE("sinks: the Boss-Bodenheimer cloud fragments into a binary", "[validation][sinks]") {
  const std::string dir = run_config("configs/examples/boss_bodenheimer.yaml", "boss_bodenheimer");
  const auto st = read_stats(dir);
  const double t_ff = 0.5 * M_PI * std::sqrt(0.5);  // (pi/2) (R^3 / 2GM)^(1/2) in code units
  const auto& count = st.at("sinks.count");
  const auto& time = st.at("time");
  REQUIRE(count.back() >= 2);
  const auto first = std::find_if(count.begin(), count.end(), [](double c) { return c > 0; }) - count.begin();
  INFO("first sink at t = " << time[static_cast<std::size_t>(first)] / t_ff << " t_ff");
  CHECK(time[static_cast<std::size_t>(first)] > 1.0 * t_ff);
  CHECK(time[static_cast<std::size_t>(first)] < 1.6 * t_ff);
  const cloudfall::Particles p0 = read_particles(snapshot_path(dir, 0));
  const cloudfall::Particles p36 = read_particles(snapshot_path(dir, 36));
  // Round-off of summing ~10^4 masses in two orders: up to N eps ~ 1e-12.
  CHECK(std::abs(total_mass(p36) - total_mass(p0)) < 1e-12 * total_mass(p0));
  // Angular momentum through sink formation: the tree's forces are not pairwise antisymmetric and
  // the sub-steps of individual steps are not all synchronous, so neither momentum nor angular
  // momentum is exact; the bound on L is 1%.
  const double l0 = st.at("lz").front();
  CHECK(std::abs(st.at("lz").back() / l0 - 1.0) < 0.01);
  // Momentum: against the scale sum m |v| of the same rows.
  double scale = 0;
  for (double e : st.at("e_kin")) scale = std::max(scale, std::sqrt(2.0 * e * total_mass(p0)));
  for (const char* c : {"px", "py", "pz"}) {
    INFO(c);
    CHECK(max_abs_change(st.at(c)) < 5e-3 * scale);
  }
}
