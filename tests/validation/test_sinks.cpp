// Sink particles end to end (issue 13): conservation through creation and accretion, and the
// Boss & Bodenheimer (1979) binary (docs/validation-boss-bodenheimer.md).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "validation_support.hpp"

using namespace validation;


// configs/tests/sink_collapse.yaml: direct gravity (pairwise antisymmetric), central SPH forces and
// global steps conserve momentum and angular momentum to round-off; creation and accretion do so
// by construction (plugins/sinks_bbp95/README.md). Round-off: ~1e-16 per term, a few hundred
// terms per particle and 137 steps give ~1e-13 of the scale Σ m|v| (or Σ m |r||v|).
TEST_CASE("sinks: a cold collapse conserves mass, momentum and angular momentum through sink formation",
          "[validation][sinks]") {
  const std::string dir = run_config("configs/tests/sink_collapse.yaml", "sink_collapse");
  const auto st = read_stats(dir);
  const auto& count = st.at("sinks.count");
  REQUIRE(count.back() >= 1);
  // The sink forms late in the run: some rows before it and some after.
  const auto first = std::find_if(count.begin(), count.end(), [](double c) { return c > 0; }) - count.begin();
  CHECK(first > 10);
  CHECK(count.size() - static_cast<std::size_t>(first) > 5);
  CHECK(st.at("sinks.accreted").back() > 100);  // it took in a quarter of the cloud

  // Mass: every particle's, gas and sinks, in the first and last snapshots.
  const cloudfall::Particles p0 = read_particles(snapshot_path(dir, 0));
  double t = 0;
  const cloudfall::Particles p5 = read_particles(snapshot_path(dir, 5), &t);
  REQUIRE(!p5.sinks().empty());
  CHECK(p5.size() + p5.sinks().size() < p0.size());
  // Round-off of summing ~800 masses in two orders: below N eps ~ 1e-13.
  CHECK(std::abs(total_mass(p5) - total_mass(p0)) < 1e-13 * total_mass(p0));

  // Momentum and angular momentum (orbital + spin) from stats.csv, against the scale of the terms.
  double scale_p = 0, scale_l = 0;
  for (double x : st.at("e_kin")) scale_p = std::max(scale_p, std::sqrt(2.0 * x * total_mass(p0)));
  scale_l = scale_p;  // positions are O(1) (the cloud's radius is the unit)
  for (const char* c : {"px", "py", "pz"}) {
    INFO(c);
    CHECK(max_abs_change(st.at(c)) < 1e-12 * scale_p);
  }
  for (const char* c : {"lx", "ly", "lz"}) {
    INFO(c);
    CHECK(max_abs_change(st.at(c)) < 1e-12 * scale_l);
  }
}
