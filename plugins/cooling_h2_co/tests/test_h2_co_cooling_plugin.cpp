// The `h2_co` cooling plugin class: parameters, energy_update through the run's EOS, metrics,
// dt_limit.
#include <catch2/catch.hpp>

#include <cloudfall/state.hpp>
#include <cloudfall/units.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "active_selection.hpp"
#include "eos_by_name.hpp"
#include "h2_co_cooling.hpp"
#include <cloudfall/testing.hpp>

using namespace cloudfall;
using cloudfall::testing::resolve_params;

namespace {

using testing::cloud_units;
RunContext context() { return testing::cloud_context(); }

// N particles of the standard cloud at T0, with the run's EOS (the molecular one unless named).
struct Cloud {
  explicit Cloud(std::size_t n, double T0, double rho_cgs = 8.077e-23, const std::string& eos_name = "molecular",
                 std::initializer_list<std::pair<std::string, ParamValue>> eos_params = {})
      : made(eos_name, eos_params), eos(*made.eos) {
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
  cooling_test::EosByName made;
  Eos& eos;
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
    // the two mass fractions default to the EOS's values (a composition query at setup)
    if (d.name == "hydrogen_fraction" || d.name == "helium_fraction")
      CHECK(d.doc.find("defaults to the EOS's") != std::string::npos);
    else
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

// --- the composition comes from the run's EOS (Eos role composition queries) ---

namespace {
// The net cooling rate with y from the molecular EOS's eq. 3.4 as the former inversion of mu gave it:
// y = (2/mu - Y/2)/X - 1 (eq. 3.12 inverted) with the default X = 0.75, Y = 0.25.
double y_from_mu(double mu) { return std::clamp((2.0 / mu - 0.125) / 0.75 - 1.0, 0.0, 1.0); }
}  // namespace

TEST_CASE("h2_co: y from the EOS's atomic_fraction equals the former inversion of mu (molecular, default X, Y)",
          "[cooling][plugin][composition]") {
  plugins::H2CoCooling cooling(resolve_params(plugins::H2CoCooling::describe()), context());
  // from cold molecular gas through the dissociation front (y from 0 to ~1)
  for (double rho_cgs : {8.077e-23, 1e-18, 1e-14}) {
    Cloud c(1, 70.0, rho_cgs);
    cooling.setup(c.s);
    const double rho = c.s.particles.rho[0];
    const double n_tot = rho_cgs * 0.75 / constants::m_H;
    for (double T : {60.0, 300.0, 1000.0, 1400.0, 2000.0, 3000.0, 5000.0}) {
      INFO("rho = " << rho_cgs << ", T = " << T);
      const double y = c.eos.atomic_fraction(T, rho);
      CHECK(y == Approx(y_from_mu(c.eos.mean_molecular_weight(T, rho))).margin(1e-12));
      const double net = cooling.table().rates(n_tot, T, y_from_mu(c.eos.mean_molecular_weight(T, rho))).total;
      const double u = c.eos.u_of_T(T, rho);
      const double t_old = net == 0.0 ? INFINITY : rho_cgs * u * c.s.units.specific_energy_erg_g / std::abs(net) /
                                                       c.s.units.time_s;
      CHECK(cooling.cooling_time(c.s, T, rho, u) == Approx(t_old).epsilon(1e-10));
    }
  }
}

TEST_CASE("h2_co: X and Y default to the EOS's; n_tot follows the EOS's X", "[cooling][plugin][composition]") {
  plugins::H2CoCooling cooling(resolve_params(plugins::H2CoCooling::describe()), context());
  Cloud c70(1, 70.0, 8.077e-23, "molecular", {{"hydrogen_fraction", 0.7}, {"helium_fraction", 0.28}});
  REQUIRE_NOTHROW(cooling.setup(c70.s));
  CHECK(cooling.hydrogen_fraction(c70.eos) == 0.7);
  const double rho = c70.s.particles.rho[0], u = c70.s.particles.u[0];
  const double net = cooling.table().rates(8.077e-23 * 0.7 / constants::m_H, 70.0, 0.0).total;
  CHECK(cooling.cooling_time(c70.s, 70.0, rho, u) * c70.s.units.time_s ==
        Approx(8.077e-23 * u * c70.s.units.specific_energy_erg_g / net).epsilon(1e-12));
  // the same values given explicitly are accepted
  plugins::H2CoCooling same(
      resolve_params(plugins::H2CoCooling::describe(), {{"hydrogen_fraction", 0.7}, {"helium_fraction", 0.28}}),
      context());
  CHECK_NOTHROW(same.setup(c70.s));
}

TEST_CASE("h2_co: a hydrogen or helium fraction given different from the EOS's is a located error",
          "[cooling][plugin][composition]") {
  Cloud c(1, 70.0);  // molecular, X = 0.75, Y = 0.25
  Params p = resolve_params(plugins::H2CoCooling::describe());
  p.set("hydrogen_fraction", 0.7, SourceLocation{"cloud.yaml", 12, 5, ""}, true);
  plugins::H2CoCooling x(p, context());
  try {
    x.setup(c.s);
    FAIL("a mismatched hydrogen_fraction was accepted");
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    CHECK_THAT(what, Catch::Matchers::StartsWith("cloud.yaml:12:5: h2_co.hydrogen_fraction: 0.7 differs from the "
                                                 "EOS's hydrogen mass fraction X 0.75"));
  }
  Params q = resolve_params(plugins::H2CoCooling::describe());
  q.set("helium_fraction", 0.2, SourceLocation{"cloud.yaml", 13, 5, ""}, true);
  plugins::H2CoCooling y(q, context());
  CHECK_THROWS_WITH(y.setup(c.s), Catch::Matchers::Contains("cloud.yaml:13:5: h2_co.helium_fraction: 0.2 differs"));
}

TEST_CASE("h2_co: with the isothermal or ideal-gas EOS the gas is molecular (y = 0)",
          "[cooling][plugin][composition]") {
  plugins::H2CoCooling cooling(resolve_params(plugins::H2CoCooling::describe()), context());
  for (const char* name : {"isothermal", "ideal_gas"}) {
    INFO(name);
    Cloud c(1, 70.0, 8.077e-23, name);
    REQUIRE_NOTHROW(cooling.setup(c.s));
    const double rho = c.s.particles.rho[0], u = c.s.particles.u[0];
    CHECK(c.eos.atomic_fraction(3000.0, rho) == 0.0);
    // y = 0 at 3000 K (the molecular EOS would dissociate there): n(H) = 0, all hydrogen in H2
    const double net = cooling.table().rates(8.077e-23 * 0.75 / constants::m_H, 3000.0, 0.0).total;
    CHECK(cooling.cooling_time(c.s, 3000.0, rho, u) * c.s.units.time_s ==
          Approx(8.077e-23 * u * c.s.units.specific_energy_erg_g / net).epsilon(1e-12));
  }
}

// Individual time steps: the per-particle-dt overload with every dt equal gives the active particles
// the global overload's u and T bit for bit (the same per-particle solve on the same numbers) and
// leaves the inactive ones' alone; dt_limits' minimum is dt_limit exactly.
TEST_CASE("h2_co: individual time steps: energy_update over per-particle steps, dt_limits", "[cooling][plugin]") {
  plugins::H2CoCooling cooling(
      resolve_params(plugins::H2CoCooling::describe(), {{"dt_cooling_factor", 0.5}}), context());
  CHECK(cooling.supports_individual_steps());
  Cloud c(60, 70.0);
  cooling.setup(c.s);
  Particles& p = c.s.particles;
  const double dt = 1e5 * constants::year / c.s.units.time_s;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.u[i] *= 1.0 + 0.05 * static_cast<double>(i);  // 70 K to a few hundred K
    p.T[i] = c.eos.T_of_u(p.u[i], p.rho[i]);
    p.dudt[i] = (i % 2 ? 0.1 : -0.05) * p.u[i] / dt;
  }
  c.u_start = p.u;
  const std::vector<double> u0 = p.u, T0 = p.T;

  testing::ActiveSelection sel;
  sel.select(ParticleType::Gas, p.size(), [](std::size_t i) { return i % 3 == 0; }, dt);
  sel.install_all(c.s);
  std::vector<double> limit(p.size(), std::numeric_limits<double>::infinity());
  cooling.dt_limits(c.s, ParticleType::Gas, limit.data());
  CHECK(*std::min_element(limit.begin(), limit.end()) == cooling.dt_limit(c.s));

  cooling.energy_update(c.s, c.u_start.data(), dt);  // global overload, every particle
  const std::vector<double> u_global = p.u, T_global = p.T;

  p.u = u0;
  p.T = T0;
  sel.install(c.s);
  const std::vector<double> dt_each(p.size(), dt);
  cooling.energy_update(c.s, c.u_start.data(), dt_each.data());
  std::size_t bad = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool active = sel.mask(ParticleType::Gas)[i] != 0;
    if (!testing::same_bits(p.u[i], active ? u_global[i] : u0[i])) ++bad;
    if (!testing::same_bits(p.T[i], active ? T_global[i] : T0[i])) ++bad;
  }
  CHECK(bad == 0);
  CHECK(c.s.metric(plugins::H2CoCooling::metric_solves_mean) > 0);
}
