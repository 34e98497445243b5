// The `multigrid` plugin wrapper: parameter spec, construction from resolved parameters, and one
// accelerations() call on a State (adds to a, writes phi, sets the metrics).
#include <catch2/catch.hpp>
#include <cloudfall/errors.hpp>
#include <cloudfall/state.hpp>
#include <cloudfall/testing.hpp>

#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "active_selection.hpp"
#include "multigrid_plugin.hpp"
#include "test_helpers.hpp"

using namespace cloudfall;
using cloudfall::plugins::MultigridGravityModule;

namespace {

// Resolve parameters as the core does for a YAML section: defaults filled in, given values marked given.
Params resolve(std::initializer_list<std::pair<std::string, ParamValue>> given = {}) {
  return cloudfall::testing::resolve_params(MultigridGravityModule::describe(), given);
}

// A State holding a bcc sphere of n particles (G = M = R = 1), h = 0.1, a = 0.
void bcc_state(State& s, std::size_t n) {
  const mgtest::Particles src = mgtest::bcc_sphere(n, 1.0, 1.0);
  Particles& p = s.particles;
  p.resize(src.size());
  for (std::size_t i = 0; i < src.size(); ++i) {
    p.id[i] = static_cast<std::int64_t>(i);
    p.x[i] = src.x[i];
    p.y[i] = src.y[i];
    p.z[i] = src.z[i];
    p.m[i] = src.m[i];
    p.h[i] = 0.1;
    p.ax[i] = p.ay[i] = p.az[i] = 0.0;
  }
}

}  // namespace

TEST_CASE("multigrid parameter spec is complete and its defaults are the paper's", "[plugin]") {
  const ParamSpec spec = MultigridGravityModule::describe();
  CHECK(spec.name == "multigrid");
  CHECK_FALSE(spec.description.empty());
  for (const ParamDef& d : spec.params()) {
    INFO(d.name);
    CHECK_FALSE(d.doc.empty());
    CHECK(d.default_value.has_value());
  }
  MultigridGravityModule g(resolve(), RunContext{});
  CHECK(g.settings().cell_budget == 80000);
  CHECK(g.settings().levels == 4);
  CHECK(g.settings().min_vertices == 17);
  CHECK(g.settings().tolerance == 1e-5);
  CHECK(g.settings().coarse_tolerance == 1e-2);
  CHECK(g.settings().last_sweep_change);
  CHECK(g.settings().warm_start);
  CHECK(g.settings().regrid == 0.0);  // the paper's sizing every solve; the detail interpolated onto it
  // The solve writes g into the plugin's own arrays, which it adds to a and keeps for the time step.
  CHECK_FALSE(g.settings().accumulate);
}

TEST_CASE("multigrid rejects inconsistent parameters", "[plugin]") {
  CHECK_THROWS_AS(MultigridGravityModule(resolve({{"cell_width", 0.1}}), RunContext{}), ConfigError);
  CHECK_THROWS_AS(MultigridGravityModule(resolve({{"margin_cells", 4LL}}), RunContext{}), ConfigError);
  CHECK_NOTHROW(MultigridGravityModule(resolve({{"margin_cells", 4LL}, {"deconvolve", 1LL}}), RunContext{}));
  CHECK_NOTHROW(MultigridGravityModule(resolve({{"sizing", std::string("cell_width")}, {"cell_width", 0.1}}), RunContext{}));
}

TEST_CASE("multigrid accelerations add to a, write phi and report metrics", "[plugin]") {
  State s;
  bcc_state(s, 4000);
  Particles& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) p.ax[i] = 1.0;  // something already there (hydro): gravity must add to it
  MultigridGravityModule g(resolve(), RunContext{});
  g.setup(s);
  g.accelerations(s);
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
    if (r > 0.7) continue;
    // uniform sphere: g = −r (G = M = R = 1), φ = −(3 − r²)/2
    worst = std::max(worst, std::abs(p.ax[i] - (1.0 - p.x[i])));
    // the particle's own potential G m K/H ≈ 6e-3 is excluded from phi (the continuum includes it): 1e-2
    CHECK(p.phi[i] == Approx(-0.5 * (3 - r * r)).epsilon(1e-2));
  }
  CHECK(worst < 2e-2);  // the lattice of 4000 points vs the continuum sphere, H ≈ 0.08
  CHECK(s.metric("gravity.converged") == 1.0);
  CHECK(s.metric("gravity.cycles_fine") >= 1.0);
  CHECK(s.metric("gravity.work_sweeps") > 0.0);
  CHECK(s.metric("gravity.fine_cells") <= 80000.0);
  CHECK(s.metric("gravity.H") == Approx(g.last_stats().H));
  // The time step (2 eta H / max |g|)^(1/2), eta = 0.025 by default: max |g| = G M / R^2 = 1 at the
  // surface of the uniform sphere, to the lattice's few per cent.
  const double H = g.last_stats().H;
  CHECK(g.dt_limit(s) == Approx(std::sqrt(2 * 0.025 * H / 1.0)).epsilon(0.05));
  MultigridGravityModule off(resolve({{"dt_accuracy", 0.0}}), RunContext{});
  off.setup(s);
  off.accelerations(s);
  CHECK(std::isinf(off.dt_limit(s)));
}

// Individual time steps: the grid solve takes every particle's mass at the same positions, so it is
// the full evaluation's bit for bit, and each active particle's interpolated a and phi (a function of
// the grid and its own position only) are the full evaluation's; the others' are untouched.
TEST_CASE("multigrid: individual time steps: active particles get the full evaluation's a and phi, bit for bit",
          "[plugin]") {
  // Without the warm start: the check evaluates twice on one module, and a warm second solve starts
  // from the first's detail, so it differs from it in the iteration error (tested in test_gravity).
  MultigridGravityModule g(resolve({{"cells", 20000LL}, {"warm_start", false}}), RunContext{});
  CHECK(g.supports_individual_steps());
  CHECK(cloudfall::testing::check_active_gravity(g, 3000, 29).problems() == "");
}

// warm_start: the kept lattice and the detail are the module's state; a module restored from a
// saved record continues exactly as the one that saved it (the resume contract).
TEST_CASE("multigrid warm start: save_state and restore_state continue bit for bit", "[plugin]") {
  State s;
  bcc_state(s, 4000);
  Particles& p = s.particles;
  auto contract = [&] {
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] *= 0.995;
      p.y[i] *= 0.995;
      p.z[i] *= 0.996;
    }
  };
  auto solve = [&](MultigridGravityModule& g) {
    for (std::size_t i = 0; i < p.size(); ++i) p.ax[i] = p.ay[i] = p.az[i] = 0.0;
    g.accelerations(s);
    return std::vector<double>(p.ax.begin(), p.ax.end());
  };
  MultigridGravityModule a(resolve({{"warm_start", true}}), RunContext{});
  a.setup(s);
  for (int n = 0; n < 3; ++n) {
    solve(a);
    contract();
  }
  CHECK(a.last_stats().warm);
  ModuleState saved;
  a.save_state(saved);
  CHECK(saved.reals("warm.detail").size() == static_cast<std::size_t>(a.last_stats().nx) * a.last_stats().ny * a.last_stats().nz);
  MultigridGravityModule b(resolve({{"warm_start", true}}), RunContext{});
  b.setup(s);
  b.restore_state(saved);
  const std::vector<double> ga = solve(a), gb = solve(b);
  CHECK(a.last_stats().warm);
  CHECK(b.last_stats().warm);
  CHECK(ga == gb);
  // Without the record's detail the solve starts cold and differs in its iteration error only.
  MultigridGravityModule c(resolve({{"warm_start", true}}), RunContext{});
  c.setup(s);
  const std::vector<double> gc = solve(c);
  CHECK_FALSE(c.last_stats().warm);
  CHECK(gc != ga);
}
