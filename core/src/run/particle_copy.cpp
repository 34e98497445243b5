#include "particle_copy.hpp"

#include <cstring>

#include "cloudfall/errors.hpp"

namespace cloudfall::core {

namespace {

void adopt_set(ParticleSet& from, ParticleSet& to, const std::string& source) {
  const std::string type = particle_type_name(from.type());
  const bool none = from.empty();  // a type with no particles has no group, so no fields, in the file
  for (const auto& f : to.extra_fields()) {
    if (none && !from.has_field(f.name)) continue;
    if (!from.has_field(f.name))
      throw Error(source + ": no " + type + " field '" + f.name + "', which the run's modules declare");
    const auto& info = from.extra_fields()[static_cast<std::size_t>(from.find_field(f.name).index)];
    if (info.components != f.components)
      throw Error(source + ": " + type + " field '" + f.name + "' has " + std::to_string(info.components) +
                  " components; the run's modules declare " + std::to_string(f.components));
  }
  for (const auto& f : from.extra_fields())
    if (!to.has_field(f.name))
      throw Error(source + ": " + type + " field '" + f.name + "' is declared by no module of the run now");
  const std::size_t n = from.size();  // id.size(): taken before id is moved
  to.resize(n);
  to.id = std::move(from.id);
  for (SetField f : kSetFields) to.*f = std::move(from.*f);
  for (const auto& f : to.extra_fields())
    if (n > 0) std::memcpy(to.field(f.name), from.field(f.name), sizeof(double) * static_cast<std::size_t>(f.components) * n);
}

}  // namespace

void adopt_particles(Particles& from, Particles& to, const std::string& source) {
  for (ParticleType t : all_particle_types)
    if (t != ParticleType::Gas) adopt_set(from.of(t), to.of(t), source);
  const std::size_t n = from.size();
  for (GasField f : kGasFields) to.*f = std::move(from.*f);
  adopt_set(from, to, source);  // the gas set last: its resize keeps the gas-only fields' sizes
  for (GasField f : kGasFields)
    if ((to.*f).size() != n) throw Error(source + ": the gas fields have unequal lengths");
  to.domain = from.domain;
}

}  // namespace cloudfall::core
