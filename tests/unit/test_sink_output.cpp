// The output side of sink particles (issue 13 item 3): the Spin convention in the angular-momentum
// totals (particles.hpp kSpinField).
#include <catch2/catch.hpp>

#include <algorithm>

#include "cloudfall_core/run_log.hpp"

using namespace cloudfall;
using namespace cloudfall::core;

TEST_CASE("sink output: a Spin field of a non-gas type adds to the angular-momentum totals", "[sinks]") {
  State s;
  Particles& p = s.particles;
  p.declare({kSpinField, 3, "code_mass*code_length*code_velocity", "gas: not the convention", true});
  p.resize(1);
  p.m[0] = 2, p.x[0] = 1, p.vy[0] = 3;  // l_z = 6
  p.field(kSpinField)[2] = 1000;          // not counted: the convention is for non-gas types
  ParticleSet& q = p.sinks();
  q.declare({kSpinField, 3, "code_mass*code_length*code_velocity", "intrinsic angular momentum", true});
  q.resize(2);
  q.m = {0.5, 0.25};
  q.y[1] = 2, q.vz[1] = 4;  // l_x = 0.25 * 2 * 4 = 2
  const double spin[6] = {0.1, 0.2, 0.3, 1, 2, 3};
  std::copy(spin, spin + 6, q.field(kSpinField));
  ParticleSet& stars = p.of(ParticleType::Star);
  stars.declare({kSpinField, 1, "1", "a scalar under the name: not counted", true});
  stars.resize(1);
  stars.m[0] = 1, stars.field(kSpinField)[0] = 100;

  const Totals t = compute_totals(s, {});
  CHECK(t.l[0] == Approx(2 + 1.1));
  CHECK(t.l[1] == Approx(2.2));
  CHECK(t.l[2] == Approx(6 + 3.3));

  // The orbital part takes the view's positions and velocities, the spin is added as it is.
  const double x[2] = {0, 0}, y[2] = {0, 0}, z[2] = {0, 0};
  DiagnosticView v;
  v.other[static_cast<int>(ParticleType::Sink)].x = x, v.other[static_cast<int>(ParticleType::Sink)].y = y;
  v.other[static_cast<int>(ParticleType::Sink)].z = z;
  const Totals at_origin = compute_totals(s, v);
  CHECK(at_origin.l[0] == Approx(1.1));
  CHECK(at_origin.l[2] == Approx(6 + 3.3));
}
