// Sinks beside the grid (issue 13 item 1): the grid solves for the gas only, and the sinks are
// coupled to the gas and to each other by direct softened summation with their own lengths
// (sink_coupling.hpp). Against an independent brute-force sum; the grid part unchanged by the sinks;
// momentum of the direct part; the time step; a sink without a length of its own.
#include <catch2/catch.hpp>
#include <cloudfall/state.hpp>
#include <cloudfall/testing.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "active_selection.hpp"
#include "gravity_reference.hpp"
#include "multigrid_plugin.hpp"
#include "sink_coupling.hpp"

using namespace cloudfall;
using cloudfall::plugins::MultigridGravityModule;

namespace {

MultigridGravityModule make() {
  return MultigridGravityModule(testing::resolve_params(MultigridGravityModule::describe(), {{"cells", 20000LL}}),
                                RunContext{});
}

// The direct part the README documents: a sink and a gas particle at eps = eps_s, two sinks at
// (eps_s + eps_t)/2; gas–gas pairs are the grid's.
testing::ReferencePair sink_rule(const testing::ReferencePoint& i, const testing::ReferencePoint& j, long double r) {
  if (i.type == ParticleType::Sink && j.type == ParticleType::Sink) return testing::reference_kernel(r, 0.5L * (i.eps + j.eps));
  return testing::reference_kernel(r, i.type == ParticleType::Sink ? i.eps : j.eps);
}
bool with_a_sink(const testing::ReferencePoint& i, const testing::ReferencePoint& j) {
  return i.type == ParticleType::Sink || j.type == ParticleType::Sink;
}

}  // namespace

// Tolerances: the direct part is round-off (1e-12 of each row's scale Σ m |F| r, as in direct's test);
// for the gas, its part is the difference of two evaluations that share the grid's bits, so the
// grid's own value adds one rounding of its size to that scale.
TEST_CASE("multigrid: sinks beside the grid: the direct parts against a brute-force sum, the grid part unchanged",
          "[plugin][sinks]") {
  State with, without;
  testing::gas_with_sinks(with.particles, 3000, 21);
  testing::gas_with_sinks(without.particles, 3000, 21);
  without.particles.sinks().resize(0);
  MultigridGravityModule a = make(), b = make();
  a.setup(with), b.setup(without);
  a.accelerations(with);
  b.accelerations(without);
  // The grid holds the gas alone in both: the same box and cell width.
  CHECK(a.last_stats().H == b.last_stats().H);
  CHECK(a.last_stats().nx == b.last_stats().nx);
  CHECK(a.last_stats().x0 == b.last_stats().x0);
  CHECK(a.last_stats().coarse_n == b.last_stats().coarse_n);

  const Particles& p = with.particles;
  const Particles& q = without.particles;
  const auto eps_of = [&](ParticleType t, std::size_t i) { return t == ParticleType::Sink ? p.sinks().h[i] : 0.0; };
  const testing::ReferenceField ref =
      testing::reference_sum(testing::reference_points(p, eps_of), sink_rule, with_a_sink);
  double gas_force = 0, gas_phi = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const long double grid_a = std::sqrt(q.ax[i] * q.ax[i] + q.ay[i] * q.ay[i] + q.az[i] * q.az[i]);
    const long double ex = (p.ax[i] - q.ax[i]) - ref.ax[i], ey = (p.ay[i] - q.ay[i]) - ref.ay[i],
                      ez = (p.az[i] - q.az[i]) - ref.az[i];
    gas_force = std::max(gas_force, static_cast<double>(std::sqrt(ex * ex + ey * ey + ez * ez) / (ref.a_scale[i] + grid_a)));
    gas_phi = std::max(gas_phi, static_cast<double>(std::abs((p.phi[i] - q.phi[i]) - ref.phi[i]) /
                                                    (ref.phi_scale[i] + std::abs(q.phi[i]))));
  }
  const auto sinks = testing::reference_deviation(ref, 3000, p.sinks());
  INFO("gas: force " << gas_force << ", potential " << gas_phi << "; sinks: force " << sinks.force << ", potential "
                     << sinks.potential);
  CHECK(gas_force < 1e-12);
  CHECK(gas_phi < 1e-12);
  CHECK(sinks.force < 1e-12);
  CHECK(sinks.potential < 1e-12);
  // The sinks feel no grid: their a and phi are the direct part alone (checked above), and the
  // gas's a is the grid's plus theirs: the sinks' pull is a sizeable part of it near them.
  CHECK(ref.a_scale[0] > 0);
}

// Each sink–particle pair is evaluated once, its F d given to both sides, so the direct part's
// Σ m a is the rounding of the two products m_i (m_s F d) and m_s (m_i F d) and of the sums:
// ~1e-16 of Σ m |a|. The sink–sink factors are symmetric bit for bit.
TEST_CASE("multigrid: sinks: the direct part conserves momentum to round-off", "[plugin][sinks]") {
  State s;
  testing::gas_with_sinks(s.particles, 5000, 23);
  const Particles& p = s.particles;
  const ParticleSet& k = p.sinks();
  const std::size_t n = p.size(), ns = k.size();
  std::vector<double> gx(n, 0.0), gy(n, 0.0), gz(n, 0.0), phi(n, 0.0), sx(ns), sy(ns), sz(ns), sp(ns);
  mg::SinkCoupling c;
  c.compute({p.x.data(), p.y.data(), p.z.data(), p.m.data(), n}, {k.x.data(), k.y.data(), k.z.data(), k.m.data(), ns},
            k.h.data(), 1.0, gx.data(), gy.data(), gz.data(), phi.data(), sx.data(), sy.data(), sz.data(), sp.data());
  long double px = 0, py = 0, pz = 0, scale = 0;
  auto add = [&](double m, double ax, double ay, double az) {
    px += m * ax, py += m * ay, pz += m * az;
    scale += m * std::sqrt(ax * ax + ay * ay + az * az);
  };
  for (std::size_t i = 0; i < n; ++i) add(p.m[i], gx[i], gy[i], gz[i]);
  for (std::size_t i = 0; i < ns; ++i) add(k.m[i], sx[i], sy[i], sz[i]);
  const double rel = static_cast<double>(std::sqrt(px * px + py * py + pz * pz) / scale);
  INFO("|sum m a| / sum m|a| of the direct part = " << rel);
  CHECK(rel < 1e-15);
  // And a second call gives the same bits (fixed blocks; no state kept).
  std::vector<double> gx2(n, 0.0), gy2(n, 0.0), gz2(n, 0.0), phi2(n, 0.0), sx2(ns), sy2(ns), sz2(ns), sp2(ns);
  c.compute({p.x.data(), p.y.data(), p.z.data(), p.m.data(), n}, {k.x.data(), k.y.data(), k.z.data(), k.m.data(), ns},
            k.h.data(), 1.0, gx2.data(), gy2.data(), gz2.data(), phi2.data(), sx2.data(), sy2.data(), sz2.data(),
            sp2.data());
  CHECK(gx2 == gx);
  CHECK(sx2 == sx);
}

TEST_CASE("multigrid: sinks: their own lengths set their time step, h = 0 takes the cell width", "[plugin][sinks]") {
  State s;
  testing::gas_with_sinks(s.particles, 3000, 25);
  testing::CapturingLog log;
  s.log = &log;
  MultigridGravityModule g = make();
  g.setup(s);
  g.accelerations(s);
  // (2 eta eps_i / |g_i|)^(1/2), eta = 0.025: eps = H on the grid, the sink's h for a sink.
  const double H = g.last_stats().H;
  CHECK(g.dt_limit(s) == Approx(testing::gravity_time_step_by_hand(s.particles, 0.025, H)).epsilon(1e-12));
  CHECK(log.lines.empty());

  // A sink with h = 0: the fine cell width H of the solve, as if its h were H (said once).
  const testing::DefaultedLength d = testing::defaulted_length(s, 0, H, make);
  CHECK(d.same);
  REQUIRE(d.log.size() == 1);
  CHECK(d.log[0].find("1 sinks particles have h = 0") != std::string::npos);
  s.particles.sinks().h[0] = -1.0;
  CHECK_THROWS_WITH(g.accelerations(s), Catch::Contains("softening length must be finite and >= 0"));
}

// Sinks alone (no gas): no grid, the sinks' own pairs only, and no convergence warning.
TEST_CASE("multigrid: sinks alone are summed directly", "[plugin][sinks]") {
  State s;
  testing::gas_with_sinks(s.particles, 1, 29);
  s.particles.resize(0);
  testing::CapturingLog log;
  s.log = &log;
  MultigridGravityModule g = make();
  g.setup(s);
  g.accelerations(s);
  const auto eps_of = [&](ParticleType, std::size_t i) { return s.particles.sinks().h[i]; };
  const auto d = testing::reference_deviation(
      testing::reference_sum(testing::reference_points(s.particles, eps_of), sink_rule), 0, s.particles.sinks());
  CHECK(d.force < 1e-12);
  CHECK(d.potential < 1e-12);
  CHECK(s.metric("gravity.converged") == 1.0);
  CHECK(log.lines.empty());
  CHECK(std::isfinite(g.dt_limit(s)));
}

// Individual time steps with only the sinks active: the grid solve is the same, the sinks' direct
// sums are the full evaluation's, bit for bit; the gas keeps what it had.
TEST_CASE("multigrid: sinks: individual time steps with only the sinks active", "[plugin][sinks]") {
  State s;
  testing::gas_with_sinks(s.particles, 3000, 27);
  MultigridGravityModule g = make();
  g.setup(s);
  CHECK(testing::sinks_only_active_mismatches(g, s) == 0);
}
