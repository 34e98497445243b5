#include "snapshot_loader.hpp"

#include <cloudfall/unit_grammar.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace cloudfall::snapshot_ic {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// File unit / run's code unit of each quantity: multiplying by exactly 1 when the file was written
// in the run's own units keeps every value bit for bit.
struct ToCode {
  double length, velocity, mass, specific_energy, density, temperature;
  ToCode(const FileUnits& f, const UnitSystem& run)
      : length(f.length_cm / run.length_cm),
        velocity(f.velocity_cm_s / run.velocity_cm_s),
        mass(f.mass_g / run.mass_g),
        specific_energy(f.specific_energy_erg_g / run.specific_energy_erg_g),
        density(f.density_g_cm3 / run.density_g_cm3),
        temperature(f.temperature_K) {}
};

std::vector<double> read_or_empty(const Hdf5Reader& f, const std::string& dataset) {
  return dataset.empty() ? std::vector<double>() : f.read_reals(dataset);
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// Fields the run's modules registered on this type that the file (one of cloudfall's) holds under
// the same name: values from index `first` on, converted from the dataset's cgs_conversion_factor
// to the field's own unit. The file's registered fields that no module declared, and the declared
// output fields the file lacks, go to the report.
void read_registered_fields(const Hdf5Reader& f, const TypePlan& t, std::size_t first, const UnitSystem& run,
                            ParticleSet& set, LoadReport& report) {
  for (const std::string& name : f.datasets(t.group))
    if (!cloudfall_fixed_dataset(t.type == ParticleType::Gas, name) && !set.has_field(name))
      report.unread.push_back(t.group.substr(1) + "/" + name);
  for (const FieldInfo& info : set.extra_fields()) {
    const std::string path = t.group + "/" + info.name;
    if (!f.has(path)) {
      if (info.output) report.absent.push_back(path.substr(1));
      continue;
    }
    const DatasetShape s = f.shape(path);
    const auto columns = static_cast<std::uint64_t>(info.components);
    if (s.rows != t.count || !(s.rank == 1 ? columns == 1 : s.rank == 2 && s.columns == columns))
      throw FileProblem(f.about("dataset '" + path + "' does not have the shape of the registered field '" + info.name +
                                "' (" + std::to_string(t.count) + (columns == 1 ? "" : " x 3") + " values)"));
    double factor = 1;
    if (f.has_attribute(path, "cgs_conversion_factor")) {
      const double file_cgs = f.real(path, "cgs_conversion_factor");
      const double field_cgs = parse_unit(info.unit.empty() ? "1" : info.unit, &run).cgs;
      if (file_cgs > 0 && field_cgs > 0) factor = file_cgs / field_cgs;
    }
    const std::vector<double> v = f.read_reals(path);
    double* out = set.field(info.name) + first * columns;
    for (std::size_t k = 0; k < v.size(); ++k) out[k] = v[k] * factor;
    report.fields.push_back(path.substr(1));
  }
}

void add_type(const Hdf5Reader& f, const Plan& plan, const TypePlan& t, IdPolicy ids, const UnitSystem& run,
              ParticleBuilder& b, LoadReport& report) {
  const ToCode c(plan.units, run);
  const std::vector<double> pos = f.read_reals(t.coordinates), vel = f.read_reals(t.velocities);
  const std::vector<double> mass = read_or_empty(f, t.masses);
  const std::vector<double> h = read_or_empty(f, t.smoothing);
  const std::vector<std::int64_t> id = ids == IdPolicy::File ? f.read_integers(t.ids) : std::vector<std::int64_t>();
  const double h_factor = (t.type == ParticleType::Gas ? plan.smoothing.factor : 1.0) * c.length;
  auto position = [&](std::size_t i) { return Vec3(pos[3 * i] * c.length, pos[3 * i + 1] * c.length, pos[3 * i + 2] * c.length); };
  auto velocity = [&](std::size_t i) {
    return Vec3(vel[3 * i] * c.velocity, vel[3 * i + 1] * c.velocity, vel[3 * i + 2] * c.velocity);
  };
  auto particle_mass = [&](std::size_t i) { return (mass.empty() ? t.table_mass : mass[i]) * c.mass; };
  Particles& p = b.particles();
  ParticleSet& set = p.of(t.type);
  const std::size_t first = set.size();
  if (t.type == ParticleType::Gas) {
    const std::vector<double> u = read_or_empty(f, t.energy), T = read_or_empty(f, t.temperature);
    const std::vector<double> rho = read_or_empty(f, t.density);
    b.reserve(first + t.count);
    for (std::size_t i = 0; i < t.count; ++i) {
      const std::size_t k = b.add(position(i), velocity(i), particle_mass(i), T.empty() ? kNaN : T[i] * c.temperature,
                                  u.empty() ? kNaN : u[i] * c.specific_energy);
      if (!h.empty()) p.h[k] = h[i] * h_factor;  // else 0: the hydro module's first guess
      if (!rho.empty()) p.rho[k] = rho[i] * c.density;
      if (!id.empty()) p.id[k] = id[i];
    }
  } else {
    for (std::size_t i = 0; i < t.count; ++i) {
      const std::size_t k = b.add_particle(t.type, position(i), velocity(i), particle_mass(i), h.empty() ? 0.0 : h[i] * h_factor);
      if (!id.empty()) set.id[k] = id[i];
    }
  }
  if (plan.format == SnapshotFormat::Cloudfall) {
    read_registered_fields(f, t, first, run, set, report);
  } else {  // GADGET's and SWIFT's datasets are never taken for a module's field
    for (const FieldInfo& info : set.extra_fields())
      if (info.output) report.absent.push_back(t.group.substr(1) + "/" + info.name);
  }
}

void check_unique_ids(const Hdf5Reader& f, const Particles& p) {
  std::vector<std::int64_t> all;
  all.reserve(p.total_size());
  for (ParticleType t : all_particle_types) all.insert(all.end(), p.of(t).id.begin(), p.of(t).id.end());
  std::sort(all.begin(), all.end());
  const auto repeat = std::adjacent_find(all.begin(), all.end());
  if (repeat != all.end())
    throw FileProblem(f.about("particle ID " + std::to_string(*repeat) +
                                  " is used twice (IDs must be unique over every type and every initial_conditions "
                                  "section); ids: renumber numbers the file's particles afresh"),
                      "ids");
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max({1.0, std::abs(a), std::abs(b)}); }

void set_domain(const Hdf5Reader& f, const Domain& file_domain, double length, ParticleBuilder& b) {
  Domain d = file_domain;
  for (int k = 0; k < 3; ++k) d.lo[k] *= length, d.hi[k] *= length;
  const Particles& p = b.particles();
  static const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (p.domain.periodic[k] && (!d.periodic[k] || !same(p.domain.lo[k], d.lo[k]) || !same(p.domain.hi[k], d.hi[k])))
      throw FileProblem(f.about(std::string("the file's domain differs along ") + axis[k] +
                                    " from the periodic domain an earlier initial_conditions section set"),
                        "domain");
    if (!d.periodic[k]) continue;
    for (ParticleType t : all_particle_types) {
      const ParticleSet& s = p.of(t);
      const std::vector<double>& c = k == 0 ? s.x : k == 1 ? s.y : s.z;
      for (std::size_t i = 0; i < s.size(); ++i)
        if (!(c[i] >= d.lo[k] && c[i] <= d.hi[k]))
          throw FileProblem(f.about("particle " + std::to_string(s.id[i]) + " (" + particle_type_name(t) + ") has " +
                                        axis[k] + " = " + number(c[i]) + ", outside the periodic box [" + number(d.lo[k]) +
                                        ", " + number(d.hi[k]) + "] (code units)"),
                            "domain");
    }
  }
  b.set_domain(d);
}

}  // namespace

LoadReport load_particles(const Hdf5Reader& f, const Plan& plan, IdPolicy ids, const UnitSystem& run,
                          ParticleBuilder& builder) {
  LoadReport report;
  for (const TypePlan& t : plan.types) add_type(f, plan, t, ids, run, builder, report);
  if (ids == IdPolicy::File) check_unique_ids(f, builder.particles());
  if (plan.domain) set_domain(f, *plan.domain, plan.units.length_cm / run.length_cm, builder);
  return report;
}

}  // namespace cloudfall::snapshot_ic
