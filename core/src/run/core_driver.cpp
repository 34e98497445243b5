#include "core_driver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cloudfall/comm.hpp"
#include "cloudfall_core/state_control.hpp"

namespace cloudfall::core {

namespace {

double mass_weighted_rate(const Particles& p) {
  const std::size_t n = p.size();
  double sum = 0;
#pragma omp parallel for reduction(+ : sum) schedule(static)
  for (std::size_t i = 0; i < n; ++i) sum += p.m[i] * p.dudt[i];
  return sum;
}

}  // namespace

CoreDriver::CoreDriver(ModuleSet& modules) : m_(modules) {
  for (const RoleInfo& r : roles())
    for (Stage st : r.stages)
      for (const auto& lm : m_.modules)
        if (lm.role == r.name) schedule_[static_cast<std::size_t>(st)].emplace_back(lm.name(), lm.get());
  eos_ = m_.first<Eos>();
  cooling_ = m_.first<Cooling>();
}

void CoreDriver::run_stage(Stage st, State& s) { run_stage(st, s, FiniteScope::all); }

void CoreDriver::run_stage(Stage st, State& s, FiniteScope scope) {
  for (const auto& [name, mod] : schedule_[static_cast<std::size_t>(st)]) {
    stage(name, stage_name(st), s, [&, mod = mod] { mod->run_stage(st, s); });
    check(s, name, stage_name(st), scope);
  }
}

void CoreDriver::check(const State& s, const std::string& plugin, const char* stage, FiniteScope scope) const {
  if (check_every_stage_) require_finite(s, plugin, stage, scope);
}

void CoreDriver::evaluate(State& s) {
  Particles& p = s.particles;
  const ActiveSet& act = s.active();
  if (!act.all()) {
    evaluate_active(s);
    return;
  }
  double* rate = act.individual ? p.field(kSourceRateField) : nullptr;
  if (rate) std::copy(rate, rate + p.size(), p.field(kSourceRateStartField));
  for (ParticleSet* set : p.massive_sets()) {
    const std::size_t n = set->size();
    double *ax = set->ax.data(), *ay = set->ay.data(), *az = set->az.data(), *phi = set->phi.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) ax[i] = ay[i] = az[i] = phi[i] = 0.0;
  }
  std::fill(p.dudt.begin(), p.dudt.end(), 0.0);
  for (Stage st : kEvaluationStages) {
    if (st == Stage::Sources) {
      // What the sources add to sum m du/dt is energy from outside the gas: booked in e_rad.
      if (schedule_[static_cast<std::size_t>(st)].empty()) {
        source_power_ = 0;
        continue;
      }
      if (rate) {
        std::vector<double> before = p.dudt;
        run_stage(st, s);
        for (std::size_t i = 0; i < p.size(); ++i) rate[i] = p.dudt[i] - before[i];
        source_power_ = 0;
        continue;
      }
      const double before = mass_weighted_rate(p);
      run_stage(st, s);
      source_power_ = mass_weighted_rate(p) - before;
    } else {
      run_stage(st, s);
    }
  }
}

// Individual time steps: the same stages for the active particles only; the others keep a, phi
// and dudt of their own last evaluation.
void CoreDriver::evaluate_active(State& s) {
  Particles& p = s.particles;
  const ActiveSet& act = s.active();
  for (ParticleSet* set : p.massive_sets()) {
    const ActiveSet::Type& at = act.of(set->type());
    const auto count = static_cast<std::ptrdiff_t>(at.count);
    double *ax = set->ax.data(), *ay = set->ay.data(), *az = set->az.data(), *phi = set->phi.data();
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t k = 0; k < count; ++k) {
      const std::size_t i = at.index[k];
      ax[i] = ay[i] = az[i] = phi[i] = 0.0;
    }
  }
  const ActiveSet::Type& gas = act.of(ParticleType::Gas);
  const std::size_t count = gas.count;
  for (std::size_t k = 0; k < count; ++k) p.dudt[gas.index[k]] = 0.0;
  double* rate = p.field(kSourceRateField);
  double* rate_start = p.field(kSourceRateStartField);
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = gas.index[k];
    rate_start[i] = rate[i];
    rate[i] = 0.0;
  }
  for (Stage st : kEvaluationStages) {
    if (st == Stage::Sources && !schedule_[static_cast<std::size_t>(st)].empty()) {
      std::vector<double> before(count);
      for (std::size_t k = 0; k < count; ++k) before[k] = p.dudt[gas.index[k]];
      run_stage(st, s);
      for (std::size_t k = 0; k < count; ++k) rate[gas.index[k]] = p.dudt[gas.index[k]] - before[k];
    } else if (st == Stage::Eos) {
      // Every gas particle's P, c_s and T at its predicted u: the active particles' forces read
      // their inactive neighbours' pressures, and a stale pressure there breaks the pair's energy
      // exchange (the Sedov blast's energy error was 10 times larger with the active set only).
      const ActiveSet saved = s.active();
      ActiveSet everyone = saved;
      everyone.everyone = true;
      StateControl::set_active(s, everyone);
      run_stage(st, s);
      StateControl::set_active(s, saved);
    } else {
      run_stage(st, s);
    }
  }
  source_power_ = 0;
}

// Individual time steps: the radiated energy is booked per particle over its own step; what the
// sources added over it is the mean of their rates at its two ends (the rate the integrator passes
// in dudt is the same mean of the SPH sum and the sources).
void CoreDriver::energy_update(State& s, const double* u_start, const double* dt) {
  if (!evolves_energy()) return;
  Particles& p = s.particles;
  const ActiveSet::Type& gas = s.active().of(ParticleType::Gas);
  const bool all = s.active().all();
  const auto count = static_cast<std::ptrdiff_t>(all ? p.size() : gas.count);
  const std::uint32_t* index = gas.index;
  const double* rate = p.field(kSourceRateField);
  const double* rate_start = p.field(kSourceRateStartField);
  double lost = 0, added = 0;
  if (cooling_) {
    const std::string name = m_.find(cooling_)->name();
    stage(name, "energy_update", s, [&] { cooling_->energy_update(s, u_start, dt); });
    check(s, name, "energy_update");
#pragma omp parallel for reduction(+ : lost, added) schedule(static)
    for (std::ptrdiff_t k = 0; k < count; ++k) {
      const std::size_t i = all ? static_cast<std::size_t>(k) : index[k];
      lost += p.m[i] * (u_start[i] + dt[i] * p.dudt[i] - p.u[i]);
      added += p.m[i] * dt[i] * 0.5 * (rate_start[i] + rate[i]);
    }
  } else {
#pragma omp parallel for reduction(+ : added) schedule(static)
    for (std::ptrdiff_t k = 0; k < count; ++k) {
      const std::size_t i = all ? static_cast<std::size_t>(k) : index[k];
      p.u[i] = u_start[i] + dt[i] * p.dudt[i];
      added += p.m[i] * dt[i] * 0.5 * (rate_start[i] + rate[i]);
    }
    check(s, "core", "energy_update");
  }
  StateControl::add_radiated(s, world().sum(lost - added));  // over every rank's gas
}

bool CoreDriver::evolves_energy() const { return eos_ && eos_->evolves_energy(); }

void CoreDriver::energy_update(State& s, const double* u_start, double dt) {
  if (!evolves_energy()) return;
  Particles& p = s.particles;
  const std::size_t n = p.size();
  double lost = 0;
  if (cooling_) {
    const std::string name = m_.find(cooling_)->name();
    stage(name, "energy_update", s, [&] { cooling_->energy_update(s, u_start, dt); });
    check(s, name, "energy_update");
    // The radiated energy: what the explicit rates would have given minus what the solve kept (eq. 5.1).
#pragma omp parallel for reduction(+ : lost) schedule(static)
    for (std::size_t i = 0; i < n; ++i) lost += p.m[i] * (u_start[i] + dt * p.dudt[i] - p.u[i]);
  } else {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) p.u[i] = u_start[i] + dt * p.dudt[i];
    check(s, "core", "energy_update");
  }
  StateControl::add_radiated(s, world().sum(lost - dt * source_power_));  // over every rank's gas
}

void CoreDriver::after_drift(State& s) {
  Particles& p = s.particles;
  const Domain& d = p.domain;
  if (!d.any_periodic()) return;
  for (ParticleSet* set : p.massive_sets()) {
    double* c[3] = {set->x.data(), set->y.data(), set->z.data()};
    const std::size_t n = set->size();
    for (int k = 0; k < 3; ++k) {
      if (!d.periodic[k]) continue;
      const double lo = d.lo[k], L = d.length(k);
      double* ck = c[k];
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) ck[i] -= L * std::floor((ck[i] - lo) / L);
    }
  }
}

void CoreDriver::initialise(State& s) {
  // What the initial conditions made (and setup left), before any stage: u and T may still be the
  // builder's "set from the other" NaN until the EOS's initialise.
  std::string ics;
  for (const auto& [name, ic] : m_.all_of<InitialConditions>()) ics += (ics.empty() ? "" : ", ") + name;
  check(s, ics.empty() ? std::string("core") : ics, "generate, setup", FiniteScope::before_eos_initialise);
  run_stage(Stage::Density, s, FiniteScope::before_eos_initialise);
  Particles& p = s.particles;
  if (eos_) stage(m_.find(eos_)->name(), "initialise", s, [&] { eos_->initialise(s); });
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::isnan(p.u[i])) p.u[i] = 0.0;                 // no EOS: gravity-only run
    if (!eos_ && std::isnan(p.T[i])) p.T[i] = 0.0;       // no EOS, u given: T means nothing
  }
  check(s, eos_ ? m_.find(eos_)->name() : std::string("core"), "initialise");
  evaluate(s);
}

double CoreDriver::dt_limit(const State& s, std::string* limiter) const {
  double dt = std::numeric_limits<double>::infinity();
  for (const auto& [name, mod] : m_.all()) {
    double d = std::numeric_limits<double>::infinity();
    stage(name, "dt_limit", s, [&, mod = mod] { d = mod->dt_limit(s); });
    if (!(d > 0)) throw Error("plugin '" + name + "' asked for a time step of " + std::to_string(d));
    if (d < dt) {
      dt = d;
      if (limiter) *limiter = name;
    }
  }
  return dt;
}

}  // namespace cloudfall::core
