// The `h2_co` cooling plugin class: parameters, energy_update through the run's EOS, metrics,
// dt_limit.
#include <catch2/catch.hpp>

#include <cloudfall/state.hpp>
#include <cloudfall/units.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "h2_co_cooling.hpp"
#include "molecular_eos.hpp"
#include <cloudfall/testing.hpp>

using namespace cloudfall;
using cloudfall::testing::resolve_params;

namespace {

using testing::cloud_units;
RunContext context() { return testing::cloud_context(); }

// N particles of the standard cloud at T0, with the run's molecular EOS.
struct Cloud {
  explicit Cloud(std::size_t n, double T0, double rho_cgs = 8.077e-23)
      : eos(resolve_params(plugins::MolecularEos::describe()), context()) {
    s.units = cloud_units();
    s.eos = &eos;
    eos.declare_fields(s.particles);
    eos.setup(s);
    Particles& p = s.particles;
    p.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      p.rho[i] = rho_cgs / s.units.density_g_cm3;
      p.T[i] = T0;
      p.u[i] = std::numeric_limits<double>::quiet_NaN();
      p.dudt[i] = 0.0;
    }
    eos.initialise(s);
    u_start = p.u;
  }
  plugins::MolecularEos eos;
  State s;
  std::vector<double> u_start;  // u at the start of the step (the integrator's array)
};

}  // namespace

TEST_CASE("h2_co: every parameter has a doc and a default", "[cooling][plugin]") {
  const ParamSpec spec = plugins::H2CoCooling::describe();
  CHECK(spec.name == "h2_co");
  for (const ParamDef& d : spec.params()) {
    INFO(d.name);
    CHECK_FALSE(d.doc.empty());
    CHECK(d.default_value.has_value());
  }
  CHECK(std::get<double>(*spec.find("co_abundance")->default_value) == 8.5e-5);
  CHECK(std::get<bool>(*spec.find("cosmic_rays")->default_value) == false);
}

TEST_CASE("h2_co: energy_update reproduces the implicit-step anchor (70 K, 1e5 yr -> 62.80 K)",
          "[cooling][plugin][anchor]") {
  // the anchor is one eq.-5.1 solve of the whole step with the paper's stop rule (62.804 K; the
  // step-relative default gives 62.808 K against the exact root 62.807 K, next test case): the
  // paper mode, scheme backward_euler without sub-cycling
  plugins::H2CoCooling cooling(resolve_params(plugins::H2CoCooling::describe(),
                                              {{"scheme", std::string("backward_euler")},
                                               {"substep_cooling_times", 0.0},
                                               {"stop_rule", std::string("paper")}}),
                               context());
  Cloud c(1000, 70.0);
  cooling.setup(c.s);
  const double dt = 1e5 * constants::year / c.s.units.time_s;
  cooling.energy_update(c.s, c.u_start.data(), dt);
  const Particles& p = c.s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    REQUIRE(p.T[i] == Approx(62.80).margin(0.005));  // docs/physics/implicit_update.md §10
    REQUIRE(p.u[i] == Approx(c.eos.u_of_T(p.T[i], p.rho[i])).epsilon(1e-13));
  }
  CHECK(c.s.metric(plugins::H2CoCooling::metric_evals_mean) <= 8.0);
  CHECK(c.s.metric(plugins::H2CoCooling::metric_evals_max) <= 8.0);
  CHECK(c.s.metric(plugins::H2CoCooling::metric_unconverged) == 0.0);
  CHECK(c.s.metric(plugins::H2CoCooling::metric_substeps_mean) == 1.0);
  CHECK(c.s.metric(plugins::H2CoCooling::metric_substeps_max) == 1.0);
  CHECK(c.s.metric(plugins::H2CoCooling::metric_solves_mean) == 1.0);
  CHECK(c.s.metric(plugins::H2CoCooling::metric_fallbacks) == 0.0);
  // the radiated energy per unit mass (what the core books into e_rad) is dt Lambda(T1)/rho to
  // the eq. 5.2 residual (|f| < 1e-3 u)
  const double e = c.s.units.specific_energy_erg_g;
  const double radiated = (c.u_start[0] - p.u[0]) * e;
  const double lambda_over_rho = cooling.table().rates(8.077e-23 * 0.75 / constants::m_H, p.T[0], 0.0).total / 8.077e-23;
  CHECK(radiated == Approx(1e5 * constants::year * lambda_over_rho).margin(1e-3 * c.u_start[0] * e));
  // t_cool after the step at 62.8 K, in code time, from the metric
  const double t_cool_min = c.s.metric(plugins::H2CoCooling::metric_t_cool_min) * c.s.units.time_s;
  CHECK(t_cool_min == Approx(8.077e-23 * p.u[0] * e / (lambda_over_rho * 8.077e-23)).epsilon(1e-10));
}

TEST_CASE("h2_co: the start temperature comes from u_start, not from the midpoint T", "[cooling][plugin]") {
  plugins::H2CoCooling cooling(
      resolve_params(plugins::H2CoCooling::describe(),
                     {{"scheme", std::string("backward_euler")}, {"substep_cooling_times", 0.0}}),
      context());
  Cloud c(8, 70.0);
  cooling.setup(c.s);
  for (auto& T : c.s.particles.T) T = 300.0;  // as if eos.update had run on a predicted u
  cooling.energy_update(c.s, c.u_start.data(), 1e5 * constants::year / c.s.units.time_s);
  CHECK(c.s.particles.T[3] == Approx(62.807).margin(0.005));  // exact root of eq. 5.1
}

TEST_CASE("h2_co: the default (TR-BDF2 sub-steps) follows du/dt = -Lambda/rho", "[cooling][plugin][subcycling]") {
  // defaults: tr_bdf2, step_relative, substep_cooling_times = 0.2, max_substeps = 256. A 1e5 yr
  // step at 70 K (t_cool = 4.6475e5 yr) is split into ceil(1e5 / (0.2 * 4.6475e5)) = 2 sub-steps
  // of two solves each.
  plugins::H2CoCooling cooling(resolve_params(plugins::H2CoCooling::describe()), context());
  Cloud c(64, 70.0);
  cooling.setup(c.s);
  const double dt = 1e5 * constants::year / c.s.units.time_s;
  cooling.energy_update(c.s, c.u_start.data(), dt);
  CHECK(c.s.metric(plugins::H2CoCooling::metric_substeps_mean) == 2.0);
  CHECK(c.s.metric(plugins::H2CoCooling::metric_substeps_max) == 2.0);
  CHECK(c.s.metric(plugins::H2CoCooling::metric_solves_mean) == 4.0);
  CHECK(c.s.metric(plugins::H2CoCooling::metric_fallbacks) == 0.0);
  CHECK(c.s.metric(plugins::H2CoCooling::metric_evals_mean) <= 8.0);
  CHECK(c.s.metric(plugins::H2CoCooling::metric_unconverged) == 0.0);
  // RK4 of dT/dt = -(Lambda/rho) / (du/dT) through the same EOS and table, 2000 steps (converged
  // far below the bound): two TR-BDF2 sub-steps of 0.11 t_cool give 61.249 K against 61.316 K
  // (-0.11%, which includes the stop test's 1e-3 of each solve's change); 0.5% bounds that, while
  // the single eq.-5.1 solve (62.80 K) is 2.4% off and fails.
  const double rho = 8.077e-23, e = c.s.units.specific_energy_erg_g, rho_code = c.s.particles.rho[0];
  const double n_tot = rho * 0.75 / constants::m_H;
  auto rhs = [&](double T) {
    const double dT = 1e-4 * T;
    const double du_dT = (c.eos.u_of_T(T + dT, rho_code) - c.eos.u_of_T(T - dT, rho_code)) * e / (2 * dT);
    return -cooling.table().rates(n_tot, T, 0.0).total / rho / du_dT;
  };
  double T = 70.0;
  const int steps = 2000;
  const double h = 1e5 * constants::year / steps;
  for (int k = 0; k < steps; ++k) {
    const double k1 = rhs(T), k2 = rhs(T + 0.5 * h * k1), k3 = rhs(T + 0.5 * h * k2), k4 = rhs(T + h * k3);
    T += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  WARN("1e5 yr from 70 K: sub-cycled " << c.s.particles.T[0] << " K, RK4 " << T << " K");
  CHECK(c.s.particles.T[0] == Approx(T).epsilon(5e-3));
  CHECK(c.s.particles.T[0] < 62.80);
  // energy bookkeeping: u1 = u(T1) exactly, below u_start (pure cooling)
  CHECK(c.s.particles.u[0] == Approx(c.eos.u_of_T(c.s.particles.T[0], rho_code)).epsilon(1e-13));
  CHECK(c.s.particles.u[0] < c.u_start[0]);
}

TEST_CASE("h2_co: heating by Q and no cooling below 5 K", "[cooling][plugin]") {
  plugins::H2CoCooling cooling(resolve_params(plugins::H2CoCooling::describe()), context());
  Cloud c(4, 4.0);
  cooling.setup(c.s);
  // at 4 K Lambda = 0: with Q = 0 the solve returns T0 (f(T0) = 0 exactly)
  cooling.energy_update(c.s, c.u_start.data(), 1e6 * constants::year / c.s.units.time_s);
  CHECK(c.s.particles.T[0] == Approx(4.0).epsilon(1e-9));  // u is linear in T here: the secant is exact
  CHECK(std::isinf(c.s.metric(plugins::H2CoCooling::metric_t_cool_min)));
  // Q doubling u over the step from 4 K: pure heating, Lambda = 0 until 5 K, then tiny
  Particles& p = c.s.particles;
  const double dt = 1e3 * constants::year / c.s.units.time_s;
  for (std::size_t i = 0; i < p.size(); ++i) p.dudt[i] = c.u_start[i] / dt;
  cooling.energy_update(c.s, c.u_start.data(), dt);
  CHECK(p.T[0] > 7.0);
  CHECK(p.T[0] < 8.0 + 1e-9);
}

TEST_CASE("h2_co: dt_limit is off by default and a fraction of t_cool when asked", "[cooling][plugin]") {
  Cloud c(16, 70.0);
  const plugins::H2CoCooling off(resolve_params(plugins::H2CoCooling::describe()), context());
  CHECK(std::isinf(off.dt_limit(c.s)));
  const plugins::H2CoCooling on(
      resolve_params(plugins::H2CoCooling::describe(), {{"dt_cooling_factor", 0.5}}), context());
  // t_cool(70 K) = 4.65e5 yr at the standard cloud (docs/physics/stability.md §6: 4.6e5)
  CHECK(on.dt_limit(c.s) * c.s.units.time_s / constants::year == Approx(0.5 * 4.6475e5).epsilon(1e-3));
  // the Cooling role's cooling_time(T, rho, u): the same rho u / |Lambda - Gamma|, code units
  const Particles& p = c.s.particles;
  CHECK(off.cooling_time(c.s, 70.0, p.rho[0], p.u[0]) * c.s.units.time_s / constants::year ==
        Approx(4.6475e5).epsilon(1e-3));
  CHECK(std::isinf(off.cooling_time(c.s, 4.0, p.rho[0], p.u[0])));  // Lambda = 0 at and below 5 K
}

TEST_CASE("h2_co: tabulate gives Lambda(n_tot, T) in cgs", "[cooling][plugin]") {
  const plugins::H2CoCooling cooling(resolve_params(plugins::H2CoCooling::describe()), context());
  const Table t = cooling.tabulate({{36.21, 100.0}, {70.0, 100.0}});
  REQUIRE(t.rows.size() == 4);
  // The columns, in this order.
  REQUIRE(t.columns == std::vector<std::string>{"n_tot", "T", "lambda_total", "lambda_co", "lambda_h2_h2",
                                                "lambda_h2_h", "heating_cr", "t_cool", "y"});
  CHECK(t.rows[0][2] == Approx(3.382e-26).epsilon(2e-4));  // docs/physics/cooling.md §11
  CHECK(t.rows[3][2] == Approx(1.408e-24).epsilon(2e-4));
  CHECK(t.rows[0][7] == Approx(4.6e5).margin(0.05e5));  // t_cool at the initial state: docs/physics/stability.md §6 quotes 4.6e5 yr
}
