#include "cloudfall/module.hpp"

#include "cloudfall/errors.hpp"
#include "cloudfall/roles.hpp"

namespace cloudfall {

const char* role_section(Role r) {
  switch (r) {
    case Role::InitialConditions: return "initial_conditions";
    case Role::Eos: return "eos";
    case Role::Hydro: return "hydro";
    case Role::Gravity: return "gravity";
    case Role::Cooling: return "cooling";
    case Role::Integrator: return "integrator";
    case Role::Diagnostics: return "diagnostics";
  }
  return "unknown";
}

const char* role_prefix(Role r) {
  switch (r) {
    case Role::InitialConditions: return "ic";
    case Role::Eos: return "eos";
    case Role::Hydro: return "hydro";
    case Role::Gravity: return "gravity";
    case Role::Cooling: return "cooling";
    case Role::Integrator: return "integrator";
    case Role::Diagnostics: return "diagnostics";
  }
  return "unknown";
}

Module::~Module() = default;
Table Module::tabulate(const std::vector<std::vector<double>>&) const {
  throw Error("this module does not tabulate");
}

InitialConditions::~InitialConditions() = default;
Eos::~Eos() = default;
Hydro::~Hydro() = default;
Gravity::~Gravity() = default;
Cooling::~Cooling() = default;
Integrator::~Integrator() = default;
Driver::~Driver() = default;
Diagnostics::~Diagnostics() = default;

ParticleBuilder::ParticleBuilder(Particles& p) : p_(&p) {}

void ParticleBuilder::reserve(std::size_t n) {
  for (auto* v : {&p_->x, &p_->y, &p_->z, &p_->vx, &p_->vy, &p_->vz, &p_->m, &p_->T, &p_->u}) v->reserve(n);
  p_->id.reserve(n);
}

std::size_t ParticleBuilder::add(const Vec3& pos, const Vec3& vel, double mass, double T_kelvin, double u) {
  const std::size_t i = p_->size();
  p_->resize(i + 1);
  p_->id[i] = static_cast<std::int64_t>(i);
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

std::size_t ParticleBuilder::count() const { return p_->size(); }

void ParticleBuilder::set_domain(const Domain& d) { p_->domain = d; }

}  // namespace cloudfall
