#include "isothermal_eos.hpp"

#include <cmath>
#include <sstream>

#include <cloudfall/errors.hpp>

namespace cloudfall::plugins {

ParamSpec IsothermalEos::describe() {
  ParamSpec s("isothermal", "isothermal gas: P = rho R0 T / mu (ML91 eq. 9.2)");
  s.optional_unset<double>("temperature", "gas temperature for every particle (default: each particle's initial T)")
      .unit("K")
      .min_exclusive(0.0);
  s.optional<double>("mu", 2.33, "mean molecular weight (in units of m_H)").min_exclusive(0.0);
  declare_fixed_composition(s);
  return s;
}

IsothermalEos::IsothermalEos(const Params& p, const RunContext& ctx)
    : IsothermalEos(p.has("temperature") ? std::optional<double>(p.get<double>("temperature")) : std::nullopt,
                    p.get<double>("mu"), p.get<double>("hydrogen_fraction"), fixed_helium_fraction(p), ctx.units) {}

IsothermalEos::IsothermalEos(std::optional<double> temperature, double mu, double X, double Y,
                             const UnitSystem& units)
    : temperature_(temperature), mu_(mu), X_(X), Y_(Y), zeta_(units.zeta_per_kelvin(mu)), units_(units) {
  if (!(zeta_ > 0) || !std::isfinite(zeta_)) throw Error("isothermal: the unit system is not initialised");
}

double IsothermalEos::u_of_T(double T, double) const { return 1.5 * zeta_ * T; }
double IsothermalEos::T_of_u(double u, double) const { return u / (1.5 * zeta_); }

void IsothermalEos::initialise(State& s) {
  Particles& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double T;
    if (temperature_) T = *temperature_;
    else if (std::isfinite(p.T[i]) && p.T[i] > 0) T = p.T[i];
    else if (std::isfinite(p.u[i]) && p.u[i] > 0) T = T_of_u(p.u[i], p.rho[i]);
    else {
      std::ostringstream msg;
      msg << "isothermal: particle " << p.id[i] << " has neither a positive temperature nor a positive energy";
      throw Error(msg.str());
    }
    p.T[i] = T;
    p.u[i] = u_of_T(T, p.rho[i]);
  }
}

void IsothermalEos::update(State& s) {
  Particles& p = s.particles;
  const ActiveSet& a = s.active();  // individual time steps: the active gas only
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(a.count(ParticleType::Gas, p.size()));
  const double zeta = zeta_;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t si = 0; si < n; ++si) {
    const std::size_t i = a.at(ParticleType::Gas, static_cast<std::size_t>(si));
    const double c2 = zeta * p.T[i];  // T is fixed per particle
    p.P[i] = p.rho[i] * c2;
    p.cs[i] = std::sqrt(c2);
    p.u[i] = 1.5 * c2;
  }
}

std::vector<TableAxis> IsothermalEos::tabulate_axes() const {
  return {{"rho", "g/cm^3", "gas density"}, {"T", "K", "temperature"}};
}

Table IsothermalEos::tabulate(const std::vector<std::vector<double>>& axes) const {
  Table t;
  t.columns = {"rho[g/cm^3]", "T[K]", "u[erg/g]", "P[dyn/cm^2]", "cs[cm/s]"};
  for (double rho : axes.at(0)) {
    for (double T : axes.at(1)) {
      const double rho_code = rho / units_.density_g_cm3;
      const double c2 = zeta_ * T;
      t.rows.push_back({rho, T, u_of_T(T, rho_code) * units_.specific_energy_erg_g,
                        rho_code * c2 * units_.pressure_dyn_cm2, std::sqrt(c2) * units_.velocity_cm_s});
    }
  }
  return t;
}

}  // namespace cloudfall::plugins
