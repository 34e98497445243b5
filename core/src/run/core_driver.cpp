#include "core_driver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cloudfall::core {

void CoreDriver::evaluate(State& s) {
  Particles& p = s.particles;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    p.ax[i] = p.ay[i] = p.az[i] = 0.0;
    p.dudt[i] = 0.0;
    p.phi[i] = 0.0;
  }
  if (m_.hydro) stage(m_.hydro.name(), "density", s, [&] { m_.hydro->density(s); });
  if (m_.eos) stage(m_.eos.name(), "update", s, [&] { m_.eos->update(s); });
  if (m_.hydro) stage(m_.hydro.name(), "forces", s, [&] { m_.hydro->forces(s); });
  if (m_.gravity) stage(m_.gravity.name(), "accelerations", s, [&] { m_.gravity->accelerations(s); });
}

bool CoreDriver::evolves_energy() const { return m_.eos && m_.eos->evolves_energy(); }

void CoreDriver::energy_update(State& s, double dt) {
  if (!evolves_energy()) return;
  Particles& p = s.particles;
  const std::size_t n = p.size();
  if (!m_.cooling.empty()) {
    for (auto& c : m_.cooling) stage(c.name(), "energy_update", s, [&] { c->energy_update(s, dt); });
    // The radiated energy: what the SPH heating would have given minus what the solve kept (eq. 5.1).
    double radiated = 0;
#pragma omp parallel for reduction(+ : radiated) schedule(static)
    for (std::size_t i = 0; i < n; ++i) radiated += p.m[i] * (s.u_start[i] + dt * p.dudt[i] - p.u[i]);
    s.e_rad += radiated;
    s.e_rad_last_step = radiated;
  } else {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) p.u[i] = s.u_start[i] + dt * p.dudt[i];
  }
}

void CoreDriver::after_drift(State& s) {
  Particles& p = s.particles;
  const Domain& d = p.domain;
  if (!d.any_periodic()) return;
  double* c[3] = {p.x.data(), p.y.data(), p.z.data()};
  const std::size_t n = p.size();
  for (int k = 0; k < 3; ++k) {
    if (!d.periodic[k]) continue;
    const double lo = d.lo[k], L = d.length(k);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) c[k][i] -= L * std::floor((c[k][i] - lo) / L);
  }
}

void CoreDriver::initialise(State& s) {
  if (m_.hydro) stage(m_.hydro.name(), "density", s, [&] { m_.hydro->density(s); });
  if (m_.eos) stage(m_.eos.name(), "initialise", s, [&] { m_.eos->initialise(s); });
  Particles& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::isnan(p.u[i])) p.u[i] = 0.0;  // no EOS: gravity-only run
  evaluate(s);
}

double CoreDriver::dt_limit(const State& s, std::string* limiter) const {
  double dt = std::numeric_limits<double>::infinity();
  for (const auto& [name, mod] : m_.all()) {
    double d = std::numeric_limits<double>::infinity();
    stage(name, "dt_limit", s, [&] { d = mod->dt_limit(s); });
    if (!(d > 0)) throw Error("plugin '" + name + "' asked for a time step of " + std::to_string(d));
    if (d < dt) {
      dt = d;
      if (limiter) *limiter = name;
    }
  }
  return dt;
}

}  // namespace cloudfall::core
