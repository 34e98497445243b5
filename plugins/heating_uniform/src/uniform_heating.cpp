#include "uniform_heating.hpp"

#include <limits>

namespace cloudfall::plugins {

ParamSpec UniformHeating::describe() {
  ParamSpec s("uniform", "uniform specific heating rate Gamma/rho added to du/dt (optionally below a temperature)");
  s.required<double>("rate", "specific heating rate Gamma / rho (erg per gram per second)").unit("erg/g/s");
  s.optional<double>("temperature_ceiling", std::numeric_limits<double>::infinity(),
                     "no heating of gas at or above this temperature")
      .unit("K")
      .min_exclusive(0.0)
      .allow_infinity();
  return s;
}

UniformHeating::UniformHeating(const Params& p, const RunContext& ctx)
    : rate_(p.get<double>("rate") * ctx.units.time_s / ctx.units.specific_energy_erg_g),
      T_ceiling_(p.get<double>("temperature_ceiling")) {}

void UniformHeating::heat(State& s) {
  Particles& p = s.particles;
  const ActiveSet& a = s.active();  // individual time steps: the active gas only
  const std::size_t n = a.count(ParticleType::Gas, p.size());
  const double rate = rate_, ceiling = T_ceiling_;
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = a.at(ParticleType::Gas, k);
    if (p.T[i] < ceiling) p.dudt[i] += rate;
  }
}

}  // namespace cloudfall::plugins
