#include "cloudfall/module.hpp"

#include "cloudfall/errors.hpp"
#include "cloudfall/roles.hpp"

namespace cloudfall {

Module::~Module() = default;
Table Module::tabulate(const std::vector<std::vector<double>>&) const {
  throw Error("this module does not tabulate");
}

void Module::dt_limits(const State& s, ParticleType t, double* limit) const {
  const double d = dt_limit(s);
  const ActiveSet& a = s.active();
  const std::size_t n = s.particles.of(t).size();
  const std::size_t count = a.count(t, n);
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = a.at(t, k);
    if (d < limit[i]) limit[i] = d;
  }
}

void Cooling::energy_update(State&, const double*, const double*) {
  throw Error("this cooling module does not support individual time steps (run.timesteps: individual)");
}

namespace {
[[noreturn]] void no_individual() {
  throw Error("this integrator does not support individual time steps (run.timesteps: individual)");
}
}  // namespace
void Integrator::open_steps(State&, Driver&) { no_individual(); }
void Integrator::drift(State&, Driver&, double) { no_individual(); }
void Integrator::close_steps(State&, Driver&) { no_individual(); }
void Integrator::shorten_step(State&, ParticleType, std::size_t, double, double, double) { no_individual(); }

InitialConditions::~InitialConditions() = default;
Eos::~Eos() = default;
Hydro::~Hydro() = default;
Gravity::~Gravity() = default;
Cooling::~Cooling() = default;
Integrator::~Integrator() = default;
Sinks::~Sinks() = default;
Driver::~Driver() = default;
Diagnostics::~Diagnostics() = default;
Heating::~Heating() = default;

void Hydro::run_stage(Stage st, State& s) {
  if (st == Stage::Density) density(s);
  else if (st == Stage::Forces) forces(s);
}
void Eos::run_stage(Stage st, State& s) {
  if (st == Stage::Eos) update(s);
}
void Gravity::run_stage(Stage st, State& s) {
  if (st == Stage::Gravity) accelerations(s);
}
void Heating::run_stage(Stage st, State& s) {
  if (st == Stage::Sources) heat(s);
}
void Diagnostics::run_stage(Stage st, State& s) {
  if (st == Stage::Analyse) analyse(s, s.output_dir());
}

ParticleBuilder::ParticleBuilder(Particles& p) : p_(&p), next_id_(p.next_id()) {}

void ParticleBuilder::reserve(std::size_t n) {
  for (auto* v : {&p_->x, &p_->y, &p_->z, &p_->vx, &p_->vy, &p_->vz, &p_->m, &p_->T, &p_->u}) v->reserve(n);
  p_->id.reserve(n);
}

std::size_t ParticleBuilder::add(const Vec3& pos, const Vec3& vel, double mass, double T_kelvin, double u) {
  const std::size_t i = p_->size();
  p_->resize(i + 1);
  p_->id[i] = next_id_++;
  p_->x[i] = pos.x();
  p_->y[i] = pos.y();
  p_->z[i] = pos.z();
  p_->vx[i] = vel.x();
  p_->vy[i] = vel.y();
  p_->vz[i] = vel.z();
  p_->m[i] = mass;
  p_->T[i] = T_kelvin;
  p_->u[i] = u;
  return i;
}

std::size_t ParticleBuilder::add_particle(ParticleType type, const Vec3& pos, const Vec3& vel, double mass,
                                          double h) {
  if (type == ParticleType::Gas)
    throw Error("ParticleBuilder::add_particle is for the other types; gas particles are added with add()");
  ParticleSet& set = p_->of(type);
  const std::size_t i = set.size();
  set.resize(i + 1);
  set.id[i] = next_id_++;
  set.x[i] = pos.x();
  set.y[i] = pos.y();
  set.z[i] = pos.z();
  set.vx[i] = vel.x();
  set.vy[i] = vel.y();
  set.vz[i] = vel.z();
  set.m[i] = mass;
  set.h[i] = h;
  return i;
}

std::size_t ParticleBuilder::count() const { return p_->size(); }

void ParticleBuilder::set_domain(const Domain& d) { p_->domain = d; }

}  // namespace cloudfall
