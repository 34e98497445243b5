#include "cloudfall/particles.hpp"

#include <algorithm>

#include "cloudfall/errors.hpp"

namespace cloudfall {

Particles::Particles() = default;
Particles::~Particles() = default;

void Particles::resize(std::size_t n) {
  id.resize(n);
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &ax, &ay, &az, &m, &h, &rho, &u, &dudt, &P, &cs, &T, &phi})
    v->resize(n, 0.0);
  for (std::size_t k = 0; k < extra_info_.size(); ++k)
    extra_data_[k].resize(n * static_cast<std::size_t>(extra_info_[k].components), 0.0);
}

void Particles::declare(const FieldInfo& info) {
  if (info.components != 1 && info.components != 3)
    throw Error("particle field '" + info.name + "': components must be 1 or 3");
  for (const auto& f : extra_info_) {
    if (f.name == info.name) {
      if (f.components != info.components)
        throw Error("particle field '" + info.name + "' declared twice with different shapes");
      return;  // the same field declared by two modules: shared
    }
  }
  extra_info_.push_back(info);
  extra_data_.emplace_back(size() * static_cast<std::size_t>(info.components), 0.0);
}

bool Particles::has_field(const std::string& name) const {
  return std::any_of(extra_info_.begin(), extra_info_.end(), [&](const FieldInfo& f) { return f.name == name; });
}

double* Particles::field(const std::string& name) {
  for (std::size_t k = 0; k < extra_info_.size(); ++k)
    if (extra_info_[k].name == name) return extra_data_[k].data();
  throw Error("no particle field named '" + name + "' was declared");
}

const double* Particles::field(const std::string& name) const {
  return const_cast<Particles*>(this)->field(name);
}

}  // namespace cloudfall
