#include "ideal_gas_eos.hpp"

#include <cmath>
#include <sstream>

#include <cloudfall/errors.hpp>

namespace cloudfall::plugins {

ParamSpec IdealGasEos::describe() {
  ParamSpec s("ideal_gas", "ideal gas: P = (gamma - 1) rho u");
  s.optional<double>("gamma", 5.0 / 3.0, "adiabatic index").min_exclusive(1.0);
  s.optional<double>("mu", 2.33, "mean molecular weight (in units of m_H), for T = (gamma-1) mu u / R0")
      .min_exclusive(0.0);
  declare_fixed_composition(s);
  return s;
}

IdealGasEos::IdealGasEos(const Params& p, const RunContext& ctx)
    : IdealGasEos(p.get<double>("gamma"), p.get<double>("mu"), p.get<double>("hydrogen_fraction"),
                  fixed_helium_fraction(p), ctx.units) {}

IdealGasEos::IdealGasEos(double gamma, double mu, double X, double Y, const UnitSystem& units)
    : gamma_(gamma), mu_(mu), X_(X), Y_(Y), zeta_(units.zeta_per_kelvin(mu)), units_(units) {
  if (!(zeta_ > 0) || !std::isfinite(zeta_)) throw Error("ideal_gas: the unit system is not initialised");
}

double IdealGasEos::u_of_T(double T, double) const { return zeta_ * T / (gamma_ - 1.0); }
double IdealGasEos::T_of_u(double u, double) const { return (gamma_ - 1.0) * u / zeta_; }

void IdealGasEos::initialise(State& s) {
  Particles& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::isnan(p.u[i])) {
      if (!(std::isfinite(p.T[i]) && p.T[i] >= 0)) {
        std::ostringstream msg;
        msg << "ideal_gas: particle " << p.id[i] << " has neither an energy nor a temperature";
        throw Error(msg.str());
      }
      p.u[i] = u_of_T(p.T[i], p.rho[i]);
    } else {
      p.T[i] = T_of_u(p.u[i], p.rho[i]);
    }
  }
}

void IdealGasEos::update(State& s) {
  Particles& p = s.particles;
  const ActiveSet& a = s.active();  // individual time steps: the active gas only
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(a.count(ParticleType::Gas, p.size()));
  const double g1 = gamma_ - 1.0, gamma = gamma_, zeta = zeta_;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t si = 0; si < n; ++si) {
    const std::size_t i = a.at(ParticleType::Gas, static_cast<std::size_t>(si));
    const double u = p.u[i];
    p.P[i] = g1 * p.rho[i] * u;
    p.cs[i] = std::sqrt(gamma * g1 * (u > 0 ? u : 0.0));  // a negative u is left for the caller to see in P
    p.T[i] = g1 * u / zeta;
  }
}

std::vector<TableAxis> IdealGasEos::tabulate_axes() const {
  return {{"rho", "g/cm^3", "gas density"}, {"T", "K", "temperature"}};
}

Table IdealGasEos::tabulate(const std::vector<std::vector<double>>& axes) const {
  Table t;
  t.columns = {"rho[g/cm^3]", "T[K]", "u[erg/g]", "P[dyn/cm^2]", "cs[cm/s]"};
  for (double rho : axes.at(0)) {
    for (double T : axes.at(1)) {
      const double rho_code = rho / units_.density_g_cm3;
      const double u = u_of_T(T, rho_code);
      t.rows.push_back({rho, T, u * units_.specific_energy_erg_g,
                        (gamma_ - 1.0) * rho_code * u * units_.pressure_dyn_cm2,
                        std::sqrt(gamma_ * (gamma_ - 1.0) * u) * units_.velocity_cm_s});
    }
  }
  return t;
}

}  // namespace cloudfall::plugins
