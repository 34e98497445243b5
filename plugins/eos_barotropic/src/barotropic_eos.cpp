#include "barotropic_eos.hpp"

#include <cmath>

#include <cloudfall/errors.hpp>

namespace cloudfall::plugins {

ParamSpec BarotropicEos::describe() {
  ParamSpec s("barotropic",
              "barotropic gas: P = c_s^2 rho [1 + (rho/rho_crit)^(gamma-1)], isothermal below rho_crit, adiabatic above");
  s.optional<double>("temperature", 10.0, "T0 of the isothermal branch, c_s^2 = k T0 / (mu m_H)")
      .unit("K")
      .min_exclusive(0.0);
  s.optional<double>("mu", 2.33, "mean molecular weight (in units of m_H)").min_exclusive(0.0);
  s.optional<double>("rho_crit", 1.0e-13, "density at which the gas turns adiabatic")
      .unit("g/cm^3")
      .min_exclusive(0.0);
  s.optional<double>("gamma", 1.4, "adiabatic index above rho_crit").range(1.0, 3.0);
  declare_fixed_composition(s);
  return s;
}

BarotropicEos::BarotropicEos(const Params& p, const RunContext& ctx)
    : BarotropicEos(p.get<double>("temperature"), p.get<double>("mu"),
                    p.get<double>("rho_crit") / ctx.units.density_g_cm3, p.get<double>("gamma"),
                    p.get<double>("hydrogen_fraction"), fixed_helium_fraction(p), ctx.units) {}

BarotropicEos::BarotropicEos(double T0, double mu, double rho_crit, double gamma, double X, double Y,
                             const UnitSystem& units)
    : T0_(T0), mu_(mu), rho_crit_(rho_crit), gamma_(gamma), X_(X), Y_(Y), zeta_(units.zeta_per_kelvin(mu)),
      c2_(zeta_ * T0), units_(units) {
  if (!(zeta_ > 0) || !std::isfinite(zeta_)) throw Error("barotropic: the unit system is not initialised");
  if (!(rho_crit_ > 0) || !std::isfinite(rho_crit_)) throw Error("barotropic: rho_crit must be a positive density");
}

double BarotropicEos::factor(double rho) const { return 1.0 + std::pow(rho / rho_crit_, gamma_ - 1.0); }

double BarotropicEos::sound_speed2(double rho) const {
  return c2_ * (1.0 + gamma_ * std::pow(rho / rho_crit_, gamma_ - 1.0));
}

double BarotropicEos::u_of_T(double T, double) const { return 1.5 * zeta_ * T; }
double BarotropicEos::T_of_u(double u, double) const { return u / (1.5 * zeta_); }

void BarotropicEos::initialise(State& s) { update(s); }

void BarotropicEos::update(State& s) {
  Particles& p = s.particles;
  const ActiveSet& a = s.active();  // individual time steps: the active gas only
  const auto n = static_cast<std::ptrdiff_t>(a.count(ParticleType::Gas, p.size()));
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const std::size_t i = a.at(ParticleType::Gas, static_cast<std::size_t>(k));
    const double rho = p.rho[i];
    const double f = factor(rho);
    p.P[i] = c2_ * rho * f;
    p.cs[i] = std::sqrt(sound_speed2(rho));
    p.T[i] = T0_ * f;
    p.u[i] = u_of_T(p.T[i], rho);
  }
}

std::vector<TableAxis> BarotropicEos::tabulate_axes() const { return {{"rho", "g/cm^3", "gas density"}}; }

Table BarotropicEos::tabulate(const std::vector<std::vector<double>>& axes) const {
  Table t;
  t.columns = {"rho[g/cm^3]", "T[K]", "P[dyn/cm^2]", "cs[cm/s]", "u[erg/g]"};
  for (double rho : axes.at(0)) {
    const double r = rho / units_.density_g_cm3;
    const double f = factor(r);
    t.rows.push_back({rho, T0_ * f, c2_ * r * f * units_.pressure_dyn_cm2,
                      std::sqrt(sound_speed2(r)) * units_.velocity_cm_s, u_of_T(T0_ * f, r) * units_.specific_energy_erg_g});
  }
  return t;
}

}  // namespace cloudfall::plugins
