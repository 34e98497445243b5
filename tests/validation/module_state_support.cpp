#include "module_state_support.hpp"

#include <cstring>
#include <sstream>
#include <stdexcept>

namespace module_state_test {

using cloudfall::ModuleState;
using cloudfall::ParticleSet;
using cloudfall::Particles;
using cloudfall::ParticleType;

namespace {

// The fields every particle set has, and the gas-only ones.
using SetField = std::vector<double> ParticleSet::*;
const std::pair<const char*, SetField> kSetFields[] = {
    {"x", &ParticleSet::x},   {"y", &ParticleSet::y},   {"z", &ParticleSet::z},   {"vx", &ParticleSet::vx},
    {"vy", &ParticleSet::vy}, {"vz", &ParticleSet::vz}, {"ax", &ParticleSet::ax}, {"ay", &ParticleSet::ay},
    {"az", &ParticleSet::az}, {"m", &ParticleSet::m},   {"h", &ParticleSet::h},   {"phi", &ParticleSet::phi}};
using GasField = std::vector<double> Particles::*;
const std::pair<const char*, GasField> kGasFields[] = {{"rho", &Particles::rho}, {"u", &Particles::u},
                                                       {"dudt", &Particles::dudt}, {"P", &Particles::P},
                                                       {"cs", &Particles::cs},   {"T", &Particles::T}};

// Index of the first element whose bits differ, or -1.
long long first_mismatch(const double* a, const double* b, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (!same_bits(a[i], b[i])) return static_cast<long long>(i);
  return -1;
}

std::string describe(const ModuleState::Value& v) {
  std::ostringstream os;
  os.precision(17);
  if (auto p = std::get_if<long long>(&v)) os << *p;
  else if (auto p = std::get_if<double>(&v)) os << *p;
  else if (auto p = std::get_if<std::string>(&v)) os << "text of " << p->size() << " characters";
  else if (auto p = std::get_if<std::vector<double>>(&v)) os << p->size() << " reals";
  else if (auto p = std::get_if<std::vector<long long>>(&v)) os << p->size() << " integers";
  return os.str();
}

}  // namespace

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

namespace {

void copy_set(const ParticleSet& from, ParticleSet& to) {
  const std::string type = cloudfall::particle_type_name(from.type());
  if (to.extra_fields().size() != from.extra_fields().size())
    throw std::runtime_error("the resumed modules declare other " + type + " fields than the saved run");
  for (std::size_t k = 0; k < from.extra_fields().size(); ++k)
    if (to.extra_fields()[k].name != from.extra_fields()[k].name ||
        to.extra_fields()[k].components != from.extra_fields()[k].components)
      throw std::runtime_error(type + " field " + from.extra_fields()[k].name + " is declared differently");
  to.resize(from.size());
  to.id = from.id;
  for (const auto& [name, f] : kSetFields) to.*f = from.*f;
  for (const auto& info : from.extra_fields())
    std::memcpy(to.field(info.name), from.field(info.name), sizeof(double) * info.components * from.size());
}

template <class Set, class Field>
std::string compare_field(const char* name, const Set& a, const Set& b, Field f) {
  const long long i = first_mismatch((a.*f).data(), (b.*f).data(), a.size());
  if (i < 0) return "";
  std::ostringstream os;
  os.precision(17);
  os << cloudfall::particle_type_name(a.type()) << " " << name << "[" << i << "]: " << (a.*f)[i] << " vs "
     << (b.*f)[i];
  return os.str();
}

std::string first_set_difference(const ParticleSet& a, const ParticleSet& b) {
  const std::string type = cloudfall::particle_type_name(a.type());
  if (a.size() != b.size()) return type + " counts differ";
  if (a.id != b.id) return type + " ids differ";
  for (const auto& [name, f] : kSetFields)
    if (std::string d = compare_field(name, a, b, f); !d.empty()) return d;
  if (a.extra_fields().size() != b.extra_fields().size()) return type + " registered fields differ";
  for (const auto& info : a.extra_fields()) {
    if (!b.has_field(info.name)) return type + " field " + info.name + " missing";
    const long long i = first_mismatch(a.field(info.name), b.field(info.name), a.size() * info.components);
    if (i >= 0) return type + " " + info.name + "[" + std::to_string(i) + "] differs";
  }
  return "";
}

}  // namespace

void copy_particles(const Particles& from, Particles& to) {
  for (ParticleType t : cloudfall::all_particle_types) copy_set(from.of(t), to.of(t));
  to.resize(from.size());  // the gas-only fields
  for (const auto& [name, f] : kGasFields) to.*f = from.*f;
  to.domain = from.domain;
}

std::string first_particle_difference(const Particles& a, const Particles& b) {
  for (ParticleType t : cloudfall::all_particle_types)
    if (std::string d = first_set_difference(a.of(t), b.of(t)); !d.empty()) return d;
  for (const auto& [name, f] : kGasFields)
    if (std::string d = compare_field(name, a, b, f); !d.empty()) return d;
  return "";
}

std::string first_difference(const ModuleState& a, const ModuleState& b) {
  for (const auto& [key, v] : a.values()) {
    auto it = b.values().find(key);
    if (it == b.values().end()) return "'" + key + "' missing from the second record";
    ModuleState x, y;
    x.set_value(key, v);
    y.set_value(key, it->second);
    if (x != y) return "'" + key + "': " + describe(v) + " vs " + describe(it->second);
  }
  for (const auto& [key, v] : b.values())
    if (!a.has(key)) return "'" + key + "' only in the second record";
  return "";
}

ModuleState without_wall_clock(const ModuleState& r) {
  ModuleState out;
  for (const auto& [key, v] : r.values())
    if (key.rfind("wall_clock.", 0) != 0) out.set_value(key, v);
  return out;
}

bool is_wall_clock_metric(const std::string& name) {
  const std::string tail = "seconds";
  return name.size() >= tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace module_state_test
