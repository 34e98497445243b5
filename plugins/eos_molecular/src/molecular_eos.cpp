#include "molecular_eos.hpp"

#include <cloudfall/errors.hpp>

#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>

namespace cloudfall::plugins {
namespace {

molecular::MolecularGasParams gas_from(const Params& p) {
  molecular::MolecularGasParams g;
  g.X = p.get<double>("hydrogen_fraction");
  g.Y = p.get<double>("helium_fraction");
  if (g.X + g.Y > 1.0 + 1e-12)
    p.error("helium_fraction", "hydrogen_fraction + helium_fraction exceeds 1");
  g.ortho_para = p.get<std::string>("ortho_para") == "frozen_3to1"
                     ? molecular::OrthoPara::frozen_3to1
                     : molecular::OrthoPara::equilibrium;
  return g;
}

molecular::MolecularTableOptions table_from(const Params& p) {
  molecular::MolecularTableOptions t;
  t.T_min = p.get<double>("table_T_min");
  t.T_max = p.get<double>("table_T_max");
  t.points_per_decade = p.get<int>("table_points_per_decade");
  if (!(t.T_max > t.T_min)) p.error("table_T_max", "must exceed table_T_min");
  return t;
}

}  // namespace

ParamSpec MolecularEos::describe() {
  ParamSpec s("molecular",
              "H/H2/He gas with H2 rotation, vibration and LTE dissociation (ML91 sec. 3, eqs. 3.1-3.12)");
  s.optional<double>("hydrogen_fraction", 0.75, "hydrogen mass fraction X (ML91 sec. 3)").range(0.0, 1.0);
  s.optional<double>("helium_fraction", 0.25, "helium mass fraction Y (ML91 sec. 3); CO carries no heat")
      .range(0.0, 1.0);
  s.optional<std::string>("ortho_para", "equilibrium",
                          "H2 ortho/para: equilibrium (ML91 eq. 3.9) or frozen_3to1 (docs/physics/molecular_eos.md §4)")
      .choices({"equilibrium", "frozen_3to1"});
  s.optional<double>("table_T_min", 1.0, "lowest temperature of the table; T(u) is clamped (and counted) below it")
      .unit("K")
      .min_exclusive(0.0);
  s.optional<double>("table_T_max", 1.0e5, "highest temperature of the table; T(u) is clamped (and counted) above it")
      .unit("K")
      .min_exclusive(0.0);
  s.optional<int>("table_points_per_decade", 100,
                  "accuracy of the E(H2) table: nodes per decade of T (100: T(u(T)) = T to ~1e-8)")
      .range(4, 10000);
  return s;
}

MolecularEos::MolecularEos(const Params& p, const RunContext& ctx)
    : MolecularEos(gas_from(p), table_from(p), ctx.units) {}

MolecularEos::MolecularEos(const molecular::MolecularGasParams& gas,
                           const molecular::MolecularTableOptions& table, const UnitSystem& units)
    : table_(std::make_unique<molecular::MolecularTable>(gas, table)), units_(units) {
  if (!(units_.density_g_cm3 > 0.0) || !(units_.specific_energy_erg_g > 0.0) ||
      !std::isfinite(units_.density_g_cm3) || !std::isfinite(units_.specific_energy_erg_g))
    throw Error("molecular: the unit system is not initialised");
}

void MolecularEos::declare_fields(Particles& p) {
  y_field_ = p.declare({dissociation_field, 1, "1", "fraction y of the hydrogen mass in atoms (ML91 eq. 3.2, 3.4)", true});
  mu_field_ = p.declare({mu_field, 1, "1", "mean molecular weight mu in units of m_H (ML91 eq. 3.12)", true});
}

void MolecularEos::setup(State& s) {
  out_of_range_handle_ = s.declare_metric(out_of_range_metric, "EOS states clamped to the table's temperature range so far");
}

double MolecularEos::u_of_T(double T, double rho) const {
  return table_->u(T, rho * units_.density_g_cm3) / units_.specific_energy_erg_g;
}

double MolecularEos::T_of_u(double u, double rho) const {
  return table_->T_of_u(u * units_.specific_energy_erg_g, rho * units_.density_g_cm3);
}

double MolecularEos::atomic_fraction(double T, double rho) const {
  return molecular::dissociation_fraction(T, rho * units_.density_g_cm3, table_->gas());  // eq. 3.4
}

double MolecularEos::mean_molecular_weight(double T, double rho) const {
  return molecular::mean_molecular_weight(atomic_fraction(T, rho), table_->gas());  // eq. 3.12
}

void MolecularEos::initialise(State& s) {
  Particles& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::isnan(p.u[i])) {
      if (!(std::isfinite(p.T[i]) && p.T[i] > 0.0)) {
        std::ostringstream msg;
        msg << "molecular: particle " << p.id[i] << " has neither an energy nor a temperature > 0";
        throw Error(msg.str());
      }
      p.u[i] = u_of_T(p.T[i], p.rho[i]);
    }
  }
  update_gas(s, false);
}

void MolecularEos::update(State& s) { update_gas(s, true); }

void MolecularEos::update_gas(State& s, bool active_only) {
  Particles& p = s.particles;
  const ActiveSet& a = s.active();
  const bool all = !active_only || a.all();
  double* y = p.data(y_field_);
  double* mu = p.data(mu_field_);
  const molecular::MolecularTable& table = *table_;
  const double rho_unit = units_.density_g_cm3, e_unit = units_.specific_energy_erg_g;
  const double P_unit = units_.pressure_dyn_cm2, v_unit = units_.velocity_cm_s;
  const auto n = static_cast<std::ptrdiff_t>(all ? p.size() : a.of(ParticleType::Gas).count);
  const std::uint32_t* index = all ? nullptr : a.of(ParticleType::Gas).index;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t si = 0; si < n; ++si) {
    const auto i = index ? static_cast<std::size_t>(index[si]) : static_cast<std::size_t>(si);
    const double rho = p.rho[i] * rho_unit;
    const double guess = std::isfinite(p.T[i]) ? p.T[i] : 0.0;  // last T speeds up the inversion
    const double T = table.T_of_u(p.u[i] * e_unit, rho, guess);
    const molecular::MolecularState st = table.state(T, rho);
    p.T[i] = T;
    p.P[i] = st.P / P_unit;     // eq. 3.11
    p.cs[i] = st.c_s / v_unit;  // c_s^2 = Gamma_1 P / rho
    y[i] = st.y;
    mu[i] = st.mu;
  }
  s.set_metric(out_of_range_handle_, static_cast<double>(table.out_of_range_count()));
}

void MolecularEos::finish(State& s) {
  if (s.log && table_->out_of_range_count() > 0) {
    std::ostringstream msg;
    msg << "molecular: " << table_->out_of_range_count() << " EOS evaluations were outside ["
        << table_->T_min() << ", " << table_->T_max() << "] K and clamped";
    s.log->warn(msg.str());
  }
}

// Checkpoints: the count of clamped evaluations (the cumulative eos.out_of_table column and
// finish's warning). The table is built from the parameters alone; the inversion's first guess
// is the particle's last T, which lives in particles.T.
void MolecularEos::save_state(ModuleState& record) const {
  record.put("out_of_range", static_cast<long long>(table_->out_of_range_count()));
}

void MolecularEos::restore_state(const ModuleState& record) {
  table_->set_out_of_range_count(static_cast<std::uint64_t>(record.integer("out_of_range")));
}

std::vector<TableAxis> MolecularEos::tabulate_axes() const {
  return {{"rho", "g/cm^3", "gas density"}, {"T", "K", "temperature"}};
}

Table MolecularEos::tabulate(const std::vector<std::vector<double>>& axes) const {
  Table t;
  // cgs throughout: rho g/cm^3, T K, u erg/g, P dyn/cm^2, c_s cm/s; gamma_eff is the sound-speed
  // index Gamma_1 = (d ln P / d ln rho) at constant entropy, gamma_u = 1 + P/(rho u), f_tot in K.
  t.columns = {"rho", "T", "u", "P", "mu", "y", "gamma_eff", "c_s", "gamma_u", "f_tot"};
  for (double rho : axes.at(0)) {
    for (double T : axes.at(1)) {
      const molecular::MolecularState st = table_->state(T, rho);
      t.rows.push_back({rho, T, st.u, st.P, st.mu, st.y, st.gamma, st.c_s, 1.0 + st.P / (rho * st.u),
                        molecular::f_tot(T, table_->gas().ortho_para)});
    }
  }
  return t;
}

}  // namespace cloudfall::plugins
