// Direct summation with sinks (issue 13 item 1): every pair of gas and sinks softened with the
// cubic-spline kernel at eps_ij = (eps_i + eps_j)/2, a sink's eps being its own h, in both softening
// modes; against an independent brute-force sum; momentum; the time step; individual time steps
// with only the sinks active.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "active_selection.hpp"
#include "direct_gravity.hpp"
#include "gravity_reference.hpp"
#include <cloudfall/testing.hpp>

using namespace cloudfall;
using cloudfall::plugins::DirectGravity;

namespace {

DirectGravity make(const std::string& mode) {
  return mode == "fixed"
             ? DirectGravity(testing::resolve_params(DirectGravity::describe(), {{"softening", 0.01}}), RunContext{})
             : DirectGravity(testing::resolve_params(DirectGravity::describe(), {{"softening_mode", mode},
                                                                                 {"softening_factor", 1.5}}),
                             RunContext{});
}

// The softening length the module documents for each particle: gas `softening` (fixed) or
// factor × h; a sink its own h.
std::function<double(ParticleType, std::size_t)> eps_of(const Particles& p, const std::string& mode) {
  return [&p, mode](ParticleType t, std::size_t i) {
    if (t != ParticleType::Gas) return p.of(t).h[i];
    return mode == "fixed" ? 0.01 : 1.5 * p.h[i];
  };
}

// A gas_with_sinks set of n_gas gas particles, evaluated once by g.
void evaluate(State& s, DirectGravity& g, std::size_t n_gas, unsigned seed) {
  testing::gas_with_sinks(s.particles, n_gas, seed);
  g.setup(s);
  g.accelerations(s);
}

}  // namespace

// Round-off: each pair term carries a few ulp (the kernel's polynomials, the one division of
// mean_softening_inverses), a row of N = 2000 terms at most ~N ulp of its scale Σ m |F| r in the
// worst case: 1e-12 of that scale is round-off with a margin. A wrong pair rule (the max of the two
// lengths, or the gas's fixed length for a sink) moves the close pairs' terms by O(1): ~1e-2 of the
// scale for the two sinks inside the gas.
TEST_CASE("direct gravity: gas and sinks of different softenings: forces and potentials against a brute-force sum",
          "[gravity_direct]") {
  for (const std::string mode : {"fixed", "smoothing_length"}) {
    INFO("softening_mode " << mode);
    State s;
    DirectGravity g = make(mode);
    evaluate(s, g, 2000, 3);
    const auto pts = testing::reference_points(s.particles, eps_of(s.particles, mode));
    const testing::ReferenceField ref = testing::reference_sum(pts, testing::mean_softening);
    const auto gas = testing::reference_deviation(ref, 0, s.particles);
    const auto sinks = testing::reference_deviation(ref, 2000, s.particles.sinks());
    INFO("gas: force " << gas.force << ", potential " << gas.potential << "; sinks: force " << sinks.force
                       << ", potential " << sinks.potential);
    CHECK(gas.force < 1e-12);
    CHECK(gas.potential < 1e-12);
    CHECK(sinks.force < 1e-12);
    CHECK(sinks.potential < 1e-12);
    // The rule matters: with max(eps_i, eps_j) the sinks inside the gas would be far off.
    const testing::ReferenceField wrong = testing::reference_sum(
        pts, [](const testing::ReferencePoint& i, const testing::ReferencePoint& j, long double r) {
          return testing::reference_kernel(r, std::max(i.eps, j.eps));
        });
    CHECK(testing::reference_deviation(wrong, 2000, s.particles.sinks()).force > 1e-4);
  }
}

// Each pair's factor F is bit-identical in its two rows (symmetric inputs), so the pair forces are
// equal and opposite up to the rounding of m_j F d against m_i F d; Σ m a is the rounding of the
// row sums: ~1e-16 sqrt(N) of Σ m |a|.
TEST_CASE("direct gravity: gas and sinks: the sum of m a vanishes to round-off", "[gravity_direct]") {
  for (const std::string mode : {"fixed", "smoothing_length"}) {
    State s;
    DirectGravity g = make(mode);
    evaluate(s, g, 3000, 5);
    const double rel = testing::relative_momentum_change(s.particles);
    INFO(mode << ": |sum m a| / sum m|a| = " << rel);
    CHECK(rel < 1e-14);
  }
}

TEST_CASE("direct gravity: fixed softening: the sinks' own lengths set their time step, h = 0 takes the softening",
          "[gravity_direct]") {
  State s;
  testing::CapturingLog log;
  s.log = &log;
  DirectGravity g = make("fixed");
  evaluate(s, g, 1000, 7);
  // (2 eta eps_i / |g_i|)^(1/2), eta = 0.025: eps = 0.01 for the gas, the sink's h for a sink.
  CHECK(g.dt_limit(s) == Approx(testing::gravity_time_step_by_hand(s.particles, 0.025, 0.01)).epsilon(1e-12));
  CHECK(log.lines.empty());

  // A sink with h = 0 has no length of its own: it takes `softening`, as if its h were 0.01 (said once).
  const testing::DefaultedLength d = testing::defaulted_length(s, 1, 0.01, [] { return make("fixed"); });
  CHECK(d.same);
  REQUIRE(d.log.size() == 1);
  CHECK(d.log[0].find("1 sinks particles have h = 0") != std::string::npos);
  // With lengths that follow h there is nothing to fall back on: an error naming the type.
  s.particles.sinks().h[1] = 0.0;
  DirectGravity sl = make("smoothing_length");
  sl.setup(s);
  CHECK_THROWS_WITH(sl.accelerations(s), Catch::Contains("a sinks particle has softening length h = 0"));
}

// Individual time steps with only the sinks active (their own bins): each gets the full
// evaluation's a and phi bit for bit, and every gas particle keeps what it had.
TEST_CASE("direct gravity: individual time steps: only the sinks active", "[gravity_direct]") {
  for (const std::string mode : {"fixed", "smoothing_length"}) {
    INFO("softening_mode " << mode);
    State s;
    testing::gas_with_sinks(s.particles, 1500, 9);
    DirectGravity g = make(mode);
    g.setup(s);
    CHECK(testing::sinks_only_active_mismatches(g, s) == 0);
  }
}
