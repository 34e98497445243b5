// HDF5 snapshots in the GADGET-2/3 HDF5 layout, which yt's GadgetHDF5 frontend and pynbody's
// GadgetHDFSnap recognise, plus cloudfall's own metadata (issue 2, "Output"):
//
//   /Header     GADGET attributes (Time, NumPart_ThisFile int32[6], NumPart_Total uint32[6],
//               NumPart_Total_HighWord, MassTable = 0 (masses per particle), NumFilesPerSnapshot = 1,
//               BoxSize, Redshift = Omega0 = OmegaLambda = 0, HubbleParam = 1, Flag_* true to the
//               run (Flag_Cooling = 1 with a cooling module), Flag_DoublePrecision = 1) and cloudfall's Step, CodeVersion, Periodic,
//               DomainLeftEdge, DomainRightEdge (Particles::domain, for the round trip).
//   /PartType0  one dataset per field, N or N x 3, float64 (ParticleIDs int64); each with the
//               attributes units, cgs_conversion_factor, description, and a_scaling = h_scaling = 0
//               (GADGET-4's comoving exponents, which pynbody looks for).
//   /Units      cgs value of each code unit: mass_g, length_cm, ..., and the GADGET/OWLS names
//               UnitLength_in_cm, UnitMass_in_g, UnitVelocity_in_cm_per_s, UnitTime_in_s,
//               UnitEnergy_in_cgs, UnitDensity_in_cgs, UnitPressure_in_cgs (pynbody reads /Units;
//               yt's GadgetHDF5 frontend reads no units from the file and takes them as unit_base).
//   /Config     attribute yaml: the resolved configuration.
//
// On several ranks (docs/mpi.md §4) the file is one, written collectively with parallel HDF5: each
// dataset has every rank's particles, rank 0's first, each rank writing its own rows; NumPart_* are
// the totals. A reader cannot tell it from a file written by one process.
//
// Strings are variable-length UTF-8 (h5py reads them as str). Registered vector fields are taken
// to be particle-major in Particles::field (x0 y0 z0 x1 ...), i.e. written as N x 3 unchanged.
#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <mpi.h>

#include "cloudfall/comm.hpp"
#include "cloudfall/errors.hpp"
#include "cloudfall/unit_grammar.hpp"
#include "cloudfall_core/snapshot.hpp"
#include "hdf5_support.hpp"

namespace cloudfall::core {

namespace fs = std::filesystem;
using namespace h5;

namespace {

constexpr const char* kGas = "/PartType0";

std::string type_group(ParticleType t) { return "/PartType" + std::to_string(static_cast<int>(t)); }

// ---------------------------------------------------------------------------------------------
// Units

// The units, cgs factor and description written on every particle dataset.
struct DatasetInfo {
  std::string name;
  int components = 1;
  std::string unit;
  double cgs = 1;
  std::string description;
};

struct FixedScalar {
  const char* name;
  std::vector<double> Particles::*member;
  const char* unit;
  const char* description;
};

struct FixedVector {
  const char* name;
  std::vector<double> Particles::*member[3];
  const char* unit;
  const char* description;
};

const FixedVector kFixedVectors[] = {
    {"Coordinates", {&Particles::x, &Particles::y, &Particles::z}, "code_length", "position"},
    {"Velocities", {&Particles::vx, &Particles::vy, &Particles::vz}, "code_velocity", "velocity"},
    {"Acceleration", {&Particles::ax, &Particles::ay, &Particles::az}, "code_acceleration",
     "acceleration (hydro + gravity)"},
};

const FixedScalar kFixedScalars[] = {
    {"Masses", &Particles::m, "code_mass", "particle mass"},
    {"SmoothingLength", &Particles::h, "code_length", "SPH smoothing length h"},
    {"Density", &Particles::rho, "code_density", "SPH density"},
    {"InternalEnergy", &Particles::u, "code_specific_energy", "specific internal energy u"},
    {"Pressure", &Particles::P, "code_pressure", "pressure"},
    {"Temperature", &Particles::T, "K", "temperature"},
    {"Potential", &Particles::phi, "code_specific_energy", "gravitational potential (specific)"},
    {"SoundSpeed", &Particles::cs, "code_velocity", "sound speed"},
    {"InternalEnergyRate", &Particles::dudt, "code_specific_energy/code_time", "du/dt"},
};

constexpr const char* kIdsName = "ParticleIDs";

// The other particle types (/PartType1 ... /PartType5): the fields every particle has.
struct CommonScalar {
  const char* name;
  std::vector<double> ParticleSet::*member;
  const char* unit;
  const char* description;
};
struct CommonVector {
  const char* name;
  std::vector<double> ParticleSet::*member[3];
  const char* unit;
  const char* description;
};
const CommonVector kCommonVectors[] = {
    {"Coordinates", {&ParticleSet::x, &ParticleSet::y, &ParticleSet::z}, "code_length", "position"},
    {"Velocities", {&ParticleSet::vx, &ParticleSet::vy, &ParticleSet::vz}, "code_velocity", "velocity"},
    {"Acceleration", {&ParticleSet::ax, &ParticleSet::ay, &ParticleSet::az}, "code_acceleration",
     "acceleration (gravity)"},
};
const CommonScalar kCommonScalars[] = {
    {"Masses", &ParticleSet::m, "code_mass", "particle mass"},
    {"Softening", &ParticleSet::h, "code_length", "gravitational softening (or accretion) length"},
    {"Potential", &ParticleSet::phi, "code_specific_energy", "gravitational potential (specific)"},
};

bool is_common_name(const std::string& name) {
  if (name == kIdsName) return true;
  for (const auto& f : kCommonVectors)
    if (name == f.name) return true;
  for (const auto& f : kCommonScalars)
    if (name == f.name) return true;
  return false;
}

bool is_fixed_name(const std::string& name) {
  if (name == kIdsName) return true;
  for (const auto& f : kFixedVectors)
    if (name == f.name) return true;
  for (const auto& f : kFixedScalars)
    if (name == f.name) return true;
  return false;
}

void check_units_complete(const UnitSystem& u, const std::string& prefix) {
  const std::pair<const char*, double> values[] = {
      {"mass_g", u.mass_g},
      {"length_cm", u.length_cm},
      {"time_s", u.time_s},
      {"velocity_cm_s", u.velocity_cm_s},
      {"density_g_cm3", u.density_g_cm3},
      {"specific_energy_erg_g", u.specific_energy_erg_g},
      {"energy_erg", u.energy_erg},
      {"pressure_dyn_cm2", u.pressure_dyn_cm2},
      {"acceleration_cm_s2", u.acceleration_cm_s2},
  };
  for (const auto& [name, v] : values)
    if (!(std::isfinite(v) && v > 0))
      throw Error(prefix + "the unit system is incomplete (" + name + " = " + std::to_string(v) +
                  "); build it with UnitSystem::from_mass_length");
}

// /Units: cloudfall's names, then the GADGET/OWLS names that pynbody reads from /Units (and that
// yt takes as unit_base, see share/scripts/cf_snapshot.py).
struct UnitAttr {
  const char* name;
  double UnitSystem::*member;
  bool read_back;
};

const UnitAttr kUnitAttrs[] = {
    {"mass_g", &UnitSystem::mass_g, true},
    {"length_cm", &UnitSystem::length_cm, true},
    {"time_s", &UnitSystem::time_s, true},
    {"velocity_cm_s", &UnitSystem::velocity_cm_s, true},
    {"density_g_cm3", &UnitSystem::density_g_cm3, true},
    {"specific_energy_erg_g", &UnitSystem::specific_energy_erg_g, true},
    {"energy_erg", &UnitSystem::energy_erg, true},
    {"pressure_dyn_cm2", &UnitSystem::pressure_dyn_cm2, true},
    {"acceleration_cm_s2", &UnitSystem::acceleration_cm_s2, true},
    {"UnitLength_in_cm", &UnitSystem::length_cm, false},
    {"UnitMass_in_g", &UnitSystem::mass_g, false},
    {"UnitVelocity_in_cm_per_s", &UnitSystem::velocity_cm_s, false},
    {"UnitTime_in_s", &UnitSystem::time_s, false},
    {"UnitEnergy_in_cgs", &UnitSystem::energy_erg, false},
    {"UnitDensity_in_cgs", &UnitSystem::density_g_cm3, false},
    {"UnitPressure_in_cgs", &UnitSystem::pressure_dyn_cm2, false},
};

// ---------------------------------------------------------------------------------------------
// Writing

class SnapshotWriter {
 public:
  SnapshotWriter(std::string path, std::string file_name) : path_(std::move(path)), file_name_(std::move(file_name)) {}

  void write(const Particles& p, const SnapshotMeta& meta, const std::vector<DatasetInfo>& extras) {
    for (ParticleType t : all_particle_types) {  // this rank's rows of each type's datasets
      const auto k = static_cast<std::size_t>(t);
      const std::vector<std::size_t> n = world().counts(rows_of(p.of(t)));
      offset_[k] = 0;
      total_[k] = 0;
      for (int r = 0; r < static_cast<int>(n.size()); ++r) {
        if (r < world().rank()) offset_[k] += n[static_cast<std::size_t>(r)];
        total_[k] += n[static_cast<std::size_t>(r)];
      }
    }
    Hid fcpl(check_id(H5Pcreate(H5P_FILE_CREATE), where("cannot make a property list")), H5Pclose);
    Hid fapl(check_id(H5Pcreate(H5P_FILE_ACCESS), where("cannot make a property list")), H5Pclose);
    if (world().distributed()) {
      check_status(H5Pset_fapl_mpio(fapl.get(), MPI_COMM_WORLD, MPI_INFO_NULL), where("cannot set MPI-IO access"));
      xfer_ = Hid(check_id(H5Pcreate(H5P_DATASET_XFER), where("cannot make a property list")), H5Pclose);
      check_status(H5Pset_dxpl_mpio(xfer_.get(), H5FD_MPIO_COLLECTIVE), where("cannot set collective writes"));
    }
    file_ = Hid(H5Fcreate(file_name_.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), close_file);
    if (!file_.valid()) fail(where("cannot create the temporary file '" + file_name_ + "'"));

    write_header(p, meta);
    write_units(meta.units);
    write_config(meta.config_yaml);
    write_particles(p, meta.units, extras, meta.every_field);

    check_status(H5Fflush(file_.get(), H5F_SCOPE_GLOBAL), where("cannot flush '" + file_name_ + "'"));
    check_status(file_.close(), where("cannot close '" + file_name_ + "'"));
  }

 private:
  std::string where(const std::string& what) const { return "cannot write snapshot '" + path_ + "': " + what; }

  Hid make_group(const char* name, bool track_order = false) {
    Hid gcpl(check_id(H5Pcreate(H5P_GROUP_CREATE), where("cannot make a property list")), H5Pclose);
    if (track_order)  // so that read_snapshot declares the registered fields in their original order
      check_status(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
                   where("cannot set link creation order"));
    return Hid(check_id(H5Gcreate2(file_.get(), name, H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
                        where(std::string("cannot create group '") + name + "'")),
               H5Gclose);
  }

  void attr(hid_t obj, const std::string& obj_name, const char* name, hid_t file_type, hid_t mem_type,
            const void* data, hsize_t n) {
    const std::string what = "attribute '" + obj_name + "/" + name + "'";
    Hid space(n == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
    check_id(space.get(), where("cannot make the dataspace of " + what));
    Hid a(check_id(H5Acreate2(obj, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   where("cannot create " + what)),
          H5Aclose);
    check_status(H5Awrite(a.get(), mem_type, data), where("cannot write " + what));
  }
  void attr_double(hid_t obj, const std::string& o, const char* name, double v) {
    attr(obj, o, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, 0);
  }
  void attr_doubles(hid_t obj, const std::string& o, const char* name, const double* v, hsize_t n) {
    attr(obj, o, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v, n);
  }
  void attr_int32s(hid_t obj, const std::string& o, const char* name, const std::int32_t* v, hsize_t n) {
    attr(obj, o, name, H5T_STD_I32LE, H5T_NATIVE_INT32, v, n);
  }
  void attr_uint32s(hid_t obj, const std::string& o, const char* name, const std::uint32_t* v, hsize_t n) {
    attr(obj, o, name, H5T_STD_U32LE, H5T_NATIVE_UINT32, v, n);
  }
  void attr_int32(hid_t obj, const std::string& o, const char* name, std::int32_t v) {
    attr(obj, o, name, H5T_STD_I32LE, H5T_NATIVE_INT32, &v, 0);
  }
  void attr_int64(hid_t obj, const std::string& o, const char* name, std::int64_t v) {
    attr(obj, o, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v, 0);
  }
  void attr_string(hid_t obj, const std::string& o, const char* name, const std::string& v) {
    Hid type = vlen_string_type();
    const char* s = v.c_str();
    attr(obj, o, name, type.get(), type.get(), &s, 0);
  }

  // BoxSize: the domain length if periodic; otherwise the side of the origin-centred cube that
  // encloses every particle (with a 1% margin), since GADGET readers want one number.
  static double box_size(const Particles& p) {  // the same on every rank
    if (p.domain.any_periodic()) {
      double L = 0;
      for (int d = 0; d < 3; ++d) L = std::max(L, p.domain.length(d));
      if (L > 0) return L;
    }
    double r = 0;
    for (const auto* v : {&p.x, &p.y, &p.z})
      for (double c : *v)
        if (std::isfinite(c)) r = std::max(r, std::abs(c));
    r = world().max(r);
    return r > 0 ? 2.02 * r : 1.0;
  }

  void write_header(const Particles& p, const SnapshotMeta& meta) {
    const std::string o = "/Header";
    Hid g = make_group(o.c_str());
    const hid_t h = g.get();
    std::int32_t this_file[6] = {0, 0, 0, 0, 0, 0};
    std::uint32_t total[6] = {0, 0, 0, 0, 0, 0};
    std::uint32_t high[6] = {0, 0, 0, 0, 0, 0};
    for (ParticleType t : all_particle_types) {
      const std::uint64_t n = total_[static_cast<std::size_t>(t)];
      if (n > static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max()))
        throw Error(where(std::to_string(n) + " particles do not fit GADGET's NumPart_ThisFile (int32)"));
      const int k = static_cast<int>(t);
      this_file[k] = static_cast<std::int32_t>(n);
      total[k] = static_cast<std::uint32_t>(n & 0xffffffffu);
      high[k] = static_cast<std::uint32_t>(n >> 32);
    }
    const double mass_table[6] = {0, 0, 0, 0, 0, 0};  // 0: per-particle masses in Masses
    attr_double(h, o, "Time", meta.time);
    attr_int32s(h, o, "NumPart_ThisFile", this_file, 6);
    attr_uint32s(h, o, "NumPart_Total", total, 6);
    attr_uint32s(h, o, "NumPart_Total_HighWord", high, 6);
    attr_doubles(h, o, "MassTable", mass_table, 6);
    attr_int32(h, o, "NumFilesPerSnapshot", 1);
    attr_double(h, o, "BoxSize", box_size(p));
    attr_double(h, o, "Redshift", 0.0);
    attr_double(h, o, "Omega0", 0.0);
    attr_double(h, o, "OmegaLambda", 0.0);  // 0: yt and pynbody treat the run as non-cosmological
    attr_double(h, o, "HubbleParam", 1.0);
    const std::pair<const char*, bool> flags[] = {{"Flag_Sfr", meta.flag_sfr},
                                                  {"Flag_Cooling", meta.flag_cooling},
                                                  {"Flag_StellarAge", meta.flag_stellar_age},
                                                  {"Flag_Metals", meta.flag_metals},
                                                  {"Flag_Feedback", meta.flag_feedback}};
    for (const auto& [flag, on] : flags) attr_int32(h, o, flag, on ? 1 : 0);
    attr_int32(h, o, "Flag_DoublePrecision", 1);
    // cloudfall's own (no "Code" attribute: yt takes a string one for SWIFT's marker)
    attr_int64(h, o, "Step", meta.step);
    attr_string(h, o, "CodeVersion", meta.code_version);
    const std::int32_t periodic[3] = {p.domain.periodic[0], p.domain.periodic[1], p.domain.periodic[2]};
    attr_int32s(h, o, "Periodic", periodic, 3);
    attr_doubles(h, o, "DomainLeftEdge", p.domain.lo, 3);
    attr_doubles(h, o, "DomainRightEdge", p.domain.hi, 3);
  }

  void write_units(const UnitSystem& u) {
    const std::string o = "/Units";
    Hid g = make_group(o.c_str());
    for (const auto& a : kUnitAttrs) attr_double(g.get(), o, a.name, u.*(a.member));
  }

  void write_config(const std::string& yaml) {
    const std::string o = "/Config";
    Hid g = make_group(o.c_str());
    attr_string(g.get(), o, "yaml", yaml);
  }

  void write_dataset(hid_t group, const DatasetInfo& info, const void* data, std::size_t n, hid_t file_type,
                     hid_t mem_type) {
    const std::string o = group_name_ + "/" + info.name;
    const int rank = info.components == 1 ? 1 : 2;
    const hsize_t comps = static_cast<hsize_t>(info.components);
    const hsize_t dims[2] = {static_cast<hsize_t>(total_[type_]), comps};
    Hid space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
    check_id(space.get(), where("cannot make the dataspace of dataset '" + o + "'"));
    Hid d(check_id(H5Dcreate2(group, info.name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                              H5P_DEFAULT),
                   where("cannot create dataset '" + o + "'")),
          H5Dclose);
    if (!world().distributed()) {
      if (n > 0)
        check_status(H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
                     where("cannot write dataset '" + o + "'"));
    } else if (dims[0] > 0) {  // every rank takes part, those with no rows of this type too
      const hsize_t start[2] = {static_cast<hsize_t>(offset_[type_]), 0};
      const hsize_t count[2] = {static_cast<hsize_t>(n), comps};
      const hsize_t mem_dims[2] = {std::max<hsize_t>(count[0], 1), comps};
      Hid mem(H5Screate_simple(rank, mem_dims, nullptr), H5Sclose);
      check_id(mem.get(), where("cannot make the memory dataspace of dataset '" + o + "'"));
      if (n > 0) {
        check_status(H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr),
                     where("cannot select this rank's rows of dataset '" + o + "'"));
      } else {
        check_status(H5Sselect_none(space.get()), where("cannot select no rows of dataset '" + o + "'"));
        check_status(H5Sselect_none(mem.get()), where("cannot select no rows of dataset '" + o + "'"));
      }
      const double dummy = 0;
      check_status(H5Dwrite(d.get(), mem_type, mem.get(), space.get(), xfer_.get(), n > 0 ? data : &dummy),
                   where("cannot write dataset '" + o + "'"));
    }
    attr_string(d.get(), o, "units", info.unit);
    attr_double(d.get(), o, "cgs_conversion_factor", info.cgs);
    attr_string(d.get(), o, "description", info.description);
    // GADGET-4's comoving exponents, all 0: pynbody looks for them once HubbleParam is present.
    attr_double(d.get(), o, "a_scaling", 0.0);
    attr_double(d.get(), o, "h_scaling", 0.0);
  }

  void write_particles(const Particles& p, const UnitSystem& units, const std::vector<DatasetInfo>& extras,
                       bool every_field) {
    group_name_ = kGas;
    type_ = 0;
    Hid g = make_group(kGas, true);
    const std::size_t n = p.size();

    write_dataset(g.get(), {kIdsName, 1, "1", 1.0, "particle identifier"}, p.id.data(), n, H5T_STD_I64LE,
                  H5T_NATIVE_INT64);
    std::vector<double> buf(3 * n);
    for (const auto& f : kFixedVectors) {
      for (int c = 0; c < 3; ++c) {
        const std::vector<double>& v = p.*(f.member[c]);
        for (std::size_t i = 0; i < n; ++i) buf[3 * i + c] = v[i];
      }
      write_dataset(g.get(), {f.name, 3, f.unit, unit_cgs_factor(f.unit, units), f.description}, buf.data(), n,
                    H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
    }
    for (const auto& f : kFixedScalars)
      write_dataset(g.get(), {f.name, 1, f.unit, unit_cgs_factor(f.unit, units), f.description},
                    (p.*(f.member)).data(), n, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
    // registered fields: n * components values, particle-major (x0 y0 z0 x1 ...), i.e. N x 3
    for (const auto& e : extras)
      write_dataset(g.get(), e, p.field(e.name), n, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
    for (ParticleType t : all_particle_types)
      if (t != ParticleType::Gas && total_[static_cast<std::size_t>(t)] > 0) write_type(p.of(t), units, every_field);
  }

  // /PartTypeN of a type other than gas: the common fields and that type's registered fields.
  void write_type(const ParticleSet& q, const UnitSystem& units, bool every_field) {
    group_name_ = type_group(q.type());
    type_ = static_cast<std::size_t>(q.type());
    Hid g = make_group(group_name_.c_str(), true);
    const std::size_t n = rows_of(q);
    write_dataset(g.get(), {kIdsName, 1, "1", 1.0, "particle identifier"}, q.id.data(), n, H5T_STD_I64LE,
                  H5T_NATIVE_INT64);
    std::vector<double> buf(3 * n);
    for (const auto& f : kCommonVectors) {
      for (int c = 0; c < 3; ++c) {
        const std::vector<double>& v = q.*(f.member[c]);
        for (std::size_t i = 0; i < n; ++i) buf[3 * i + c] = v[i];
      }
      write_dataset(g.get(), {f.name, 3, f.unit, unit_cgs_factor(f.unit, units), f.description}, buf.data(), n,
                    H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
    }
    for (const auto& f : kCommonScalars)
      write_dataset(g.get(), {f.name, 1, f.unit, unit_cgs_factor(f.unit, units), f.description},
                    (q.*(f.member)).data(), n, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
    for (const auto& f : q.extra_fields()) {
      if (!f.output && !every_field) continue;
      if (is_common_name(f.name)) throw Error(where("registered field '" + f.name + "' clashes with a fixed field"));
      write_dataset(g.get(), {f.name, f.components, f.unit, unit_cgs_factor(f.unit, units), f.doc},
                    q.field(f.name), n, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
    }
  }

  // The rows this rank writes of set q: all of them, or none of a replicated type but on rank 0.
  static std::size_t rows_of(const ParticleSet& q) { return world().owns(q.type()) ? q.size() : 0; }

  std::string group_name_ = kGas;
  std::string path_, file_name_;
  Hid file_;
  Hid xfer_;  // collective transfers (several ranks)
  std::size_t type_ = 0;  // the type of the group being written
  std::size_t offset_[particle_type_count] = {};  // this rank's first row, per type
  std::size_t total_[particle_type_count] = {};   // rows over every rank, per type
};

void check_consistent(const Particles& p, const std::string& prefix) {
  const std::size_t n = p.size();
  const std::pair<const char*, const std::vector<double>*> fields[] = {
      {"x", &p.x},   {"y", &p.y},       {"z", &p.z},   {"vx", &p.vx}, {"vy", &p.vy},     {"vz", &p.vz},
      {"ax", &p.ax}, {"ay", &p.ay},     {"az", &p.az}, {"m", &p.m},   {"h", &p.h},       {"rho", &p.rho},
      {"u", &p.u},   {"dudt", &p.dudt}, {"P", &p.P},   {"cs", &p.cs}, {"T", &p.T},       {"phi", &p.phi},
  };
  for (const auto& [name, v] : fields)
    if (v->size() != n)
      throw Error(prefix + "particle field '" + name + "' has " + std::to_string(v->size()) + " values for " +
                  std::to_string(n) + " particles");
}

// ---------------------------------------------------------------------------------------------
// Reading

class SnapshotReader {
 public:
  explicit SnapshotReader(std::string path) : path_(std::move(path)) {
    std::error_code ec;
    const fs::file_status st = fs::status(path_, ec);
    if (!fs::exists(st)) throw Error("cannot open snapshot '" + path_ + "': no such file");
    if (fs::is_directory(st)) throw Error("cannot open snapshot '" + path_ + "': it is a directory");
    const htri_t is_hdf5 = H5Fis_hdf5(path_.c_str());
    if (is_hdf5 < 0) fail("cannot open snapshot '" + path_ + "': cannot read the file");
    if (is_hdf5 == 0) {
      H5Eclear2(H5E_DEFAULT);
      throw Error("cannot open snapshot '" + path_ + "': not an HDF5 file");
    }
    file_ = Hid(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file_.valid()) fail("cannot open snapshot '" + path_ + "'");
  }

  std::string where(const std::string& what) const { return "snapshot '" + path_ + "': " + what; }

  bool has(const std::string& object) const {
    // each component of the path in turn: H5Lexists fails on a missing intermediate group
    std::size_t pos = 0;
    while (pos != std::string::npos) {
      pos = object.find('/', pos + 1);
      const std::string prefix = object.substr(0, pos);
      if (prefix.empty() || prefix == "/") continue;
      if (H5Lexists(file_.get(), prefix.c_str(), H5P_DEFAULT) <= 0) {
        H5Eclear2(H5E_DEFAULT);
        return false;
      }
    }
    return true;
  }

  Hid open_group(const std::string& name) const {
    if (!has(name)) throw Error(where("missing group '" + name + "' (not a cloudfall snapshot?)"));
    return Hid(check_id(H5Gopen2(file_.get(), name.c_str(), H5P_DEFAULT), where("cannot open group '" + name + "'")),
               H5Gclose);
  }

  // a group or a dataset
  Hid open_object(const std::string& name) const {
    if (!has(name)) throw Error(where("no object '" + name + "'"));
    return Hid(check_id(H5Oopen(file_.get(), name.c_str(), H5P_DEFAULT), where("cannot open '" + name + "'")),
               H5Oclose);
  }

  Hid open_attr(hid_t obj, const std::string& obj_name, const char* name) const {
    const std::string what = "attribute '" + obj_name + "/" + name + "'";
    const htri_t exists = H5Aexists(obj, name);
    if (exists < 0) fail(where("cannot look up " + what));
    if (exists == 0) throw Error(where("missing " + what));
    return Hid(check_id(H5Aopen(obj, name, H5P_DEFAULT), where("cannot open " + what)), H5Aclose);
  }

  static hssize_t npoints(hid_t space) { return H5Sget_simple_extent_npoints(space); }

  std::vector<double> read_doubles(hid_t obj, const std::string& o, const char* name, std::size_t expected) const {
    Hid a = open_attr(obj, o, name);
    Hid space(H5Aget_space(a.get()), H5Sclose);
    const hssize_t n = npoints(space.get());
    if (n < 0 || static_cast<std::size_t>(n) != expected)
      throw Error(where("attribute '" + o + "/" + name + "' has " + std::to_string(n) + " values, expected " +
                        std::to_string(expected)));
    std::vector<double> v(expected);
    check_status(H5Aread(a.get(), H5T_NATIVE_DOUBLE, v.data()), where("cannot read attribute '" + o + "/" + name + "'"));
    return v;
  }
  double read_double(hid_t obj, const std::string& o, const char* name) const { return read_doubles(obj, o, name, 1)[0]; }

  std::vector<std::int64_t> read_int64s(hid_t obj, const std::string& o, const char* name, std::size_t expected) const {
    Hid a = open_attr(obj, o, name);
    Hid space(H5Aget_space(a.get()), H5Sclose);
    const hssize_t n = npoints(space.get());
    if (n < 0 || static_cast<std::size_t>(n) != expected)
      throw Error(where("attribute '" + o + "/" + name + "' has " + std::to_string(n) + " values, expected " +
                        std::to_string(expected)));
    std::vector<std::int64_t> v(expected);
    check_status(H5Aread(a.get(), H5T_NATIVE_INT64, v.data()), where("cannot read attribute '" + o + "/" + name + "'"));
    return v;
  }

  std::string read_string(hid_t attr, const std::string& what) const {
    Hid type(H5Aget_type(attr), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_STRING) throw Error(where(what + " is not a string"));
    const htri_t vlen = H5Tis_variable_str(type.get());
    if (vlen < 0) fail(where("cannot read " + what));
    if (vlen > 0) {
      Hid mem = vlen_string_type();
      char* s = nullptr;
      check_status(H5Aread(attr, mem.get(), &s), where("cannot read " + what));
      std::string out = s ? s : "";
      H5free_memory(s);
      return out;
    }
    const std::size_t size = H5Tget_size(type.get());
    Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), size + 1);
    H5Tset_strpad(mem.get(), H5T_STR_NULLTERM);
    std::vector<char> buf(size + 1, '\0');
    check_status(H5Aread(attr, mem.get(), buf.data()), where("cannot read " + what));
    return std::string(buf.data());
  }
  std::string read_string(hid_t obj, const std::string& o, const char* name) const {
    Hid a = open_attr(obj, o, name);
    return read_string(a.get(), "attribute '" + o + "/" + name + "'");
  }

  // Reads dataset /PartType0/<name> of shape N or N x components into `out` (n * components).
  void read_dataset(hid_t group, const std::string& name, std::size_t n, int components, hid_t mem_type,
                    void* out) const {
    const std::string o = group_name_ + "/" + name;
    if (!has(o)) throw Error(where("missing dataset '" + o + "'"));
    Hid d(check_id(H5Dopen2(group, name.c_str(), H5P_DEFAULT), where("cannot open dataset '" + o + "'")), H5Dclose);
    Hid space(H5Dget_space(d.get()), H5Sclose);
    hsize_t dims[2] = {0, 0};
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 1 || rank > 2) throw Error(where("dataset '" + o + "' has rank " + std::to_string(rank)));
    H5Sget_simple_extent_dims(space.get(), dims, nullptr);
    const bool ok = dims[0] == n && (components == 1 ? rank == 1 : rank == 2 && dims[1] == static_cast<hsize_t>(components));
    if (!ok) {
      const std::string shape = rank == 1 ? std::to_string(dims[0]) : std::to_string(dims[0]) + " x " + std::to_string(dims[1]);
      const std::string expected = components == 1 ? std::to_string(n) : std::to_string(n) + " x " + std::to_string(components);
      throw Error(where("dataset '" + o + "' has shape " + shape + ", expected " + expected));
    }
    if (n > 0)
      check_status(H5Dread(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out), where("cannot read dataset '" + o + "'"));
  }

  // Registered fields: every dataset in /PartType0 that is not a fixed field, in creation order.
  std::vector<FieldInfo> registered_fields(hid_t group) const {
    std::vector<std::string> names;
    auto collect = [](hid_t g, const char* name, const H5L_info_t*, void* out) -> herr_t {
      H5O_info_t info;
      if (H5Oget_info_by_name(g, name, &info, H5P_DEFAULT) >= 0 && info.type == H5O_TYPE_DATASET)
        static_cast<std::vector<std::string>*>(out)->push_back(name);
      return 0;
    };
    hsize_t idx = 0;
    if (H5Literate(group, H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, collect, &names) < 0) {
      H5Eclear2(H5E_DEFAULT);  // written without a creation-order index: alphabetical
      names.clear();
      idx = 0;
      check_status(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &idx, collect, &names),
                   where("cannot list '" + group_name_ + "'"));
    }
    std::vector<FieldInfo> fields;
    for (const auto& name : names) {
      if (group_name_ == kGas ? is_fixed_name(name) : is_common_name(name)) continue;
      const std::string o = group_name_ + "/" + name;
      Hid d(check_id(H5Dopen2(group, name.c_str(), H5P_DEFAULT), where("cannot open dataset '" + o + "'")), H5Dclose);
      Hid space(H5Dget_space(d.get()), H5Sclose);
      const int rank = H5Sget_simple_extent_ndims(space.get());
      hsize_t dims[2] = {0, 0};
      if (rank == 2) H5Sget_simple_extent_dims(space.get(), dims, nullptr);
      if (rank != 1 && !(rank == 2 && dims[1] == 3))
        throw Error(where("dataset '" + o + "' is neither N nor N x 3"));
      FieldInfo f;
      f.name = name;
      f.components = rank == 1 ? 1 : 3;
      if (H5Aexists(d.get(), "units") > 0) f.unit = read_string(d.get(), o, "units");
      if (H5Aexists(d.get(), "description") > 0) f.doc = read_string(d.get(), o, "description");
      H5Eclear2(H5E_DEFAULT);
      f.output = true;
      fields.push_back(f);
    }
    return fields;
  }

  SnapshotMeta read(Particles& p) const {
    SnapshotMeta meta;
    Hid header = open_group("/Header");
    const hid_t h = header.get();
    const std::string ho = "/Header";
    meta.time = read_double(h, ho, "Time");
    meta.step = read_int64s(h, ho, "Step", 1)[0];
    meta.code_version = read_string(h, ho, "CodeVersion");
    const auto total = read_int64s(h, ho, "NumPart_Total", 6);
    const auto high = read_int64s(h, ho, "NumPart_Total_HighWord", 6);
    const std::size_t n = static_cast<std::size_t>(total[0]) + (static_cast<std::size_t>(high[0]) << 32);
    const auto periodic = read_int64s(h, ho, "Periodic", 3);
    const auto lo = read_doubles(h, ho, "DomainLeftEdge", 3);
    const auto hi = read_doubles(h, ho, "DomainRightEdge", 3);

    Hid units = open_group("/Units");
    for (const auto& a : kUnitAttrs)
      if (a.read_back) meta.units.*(a.member) = read_double(units.get(), "/Units", a.name);

    Hid config = open_group("/Config");
    meta.config_yaml = read_string(config.get(), "/Config", "yaml");

    group_name_ = kGas;
    Hid gas = open_group(kGas);
    const hid_t g = gas.get();
    const std::vector<FieldInfo> extras = registered_fields(g);
    for (const auto& f : extras) p.declare(f);  // before resize, so that the new fields get n values
    p.resize(n);
    for (int d = 0; d < 3; ++d) {
      p.domain.periodic[d] = periodic[d] != 0;
      p.domain.lo[d] = lo[d];
      p.domain.hi[d] = hi[d];
    }

    read_dataset(g, kIdsName, n, 1, H5T_NATIVE_INT64, p.id.data());
    std::vector<double> buf(3 * n);
    for (const auto& f : kFixedVectors) {
      read_dataset(g, f.name, n, 3, H5T_NATIVE_DOUBLE, buf.data());
      for (int c = 0; c < 3; ++c) {
        std::vector<double>& v = p.*(f.member[c]);
        for (std::size_t i = 0; i < n; ++i) v[i] = buf[3 * i + c];
      }
    }
    for (const auto& f : kFixedScalars) read_dataset(g, f.name, n, 1, H5T_NATIVE_DOUBLE, (p.*(f.member)).data());
    for (const auto& f : extras) read_dataset(g, f.name, n, f.components, H5T_NATIVE_DOUBLE, p.field(f.name));
    for (ParticleType t : all_particle_types) {
      const auto k = static_cast<std::size_t>(t);
      const std::size_t nt = static_cast<std::size_t>(total[k]) + (static_cast<std::size_t>(high[k]) << 32);
      if (t != ParticleType::Gas && nt > 0) read_type(p.of(t), nt);
    }
    return meta;
  }

  void read_type(ParticleSet& q, std::size_t n) const {
    group_name_ = type_group(q.type());
    Hid grp = open_group(group_name_.c_str());
    const hid_t g = grp.get();
    const std::vector<FieldInfo> extras = registered_fields(g);
    for (const auto& f : extras) q.declare(f);
    q.resize(n);
    read_dataset(g, kIdsName, n, 1, H5T_NATIVE_INT64, q.id.data());
    std::vector<double> buf(3 * n);
    for (const auto& f : kCommonVectors) {
      read_dataset(g, f.name, n, 3, H5T_NATIVE_DOUBLE, buf.data());
      for (int c = 0; c < 3; ++c) {
        std::vector<double>& v = q.*(f.member[c]);
        for (std::size_t i = 0; i < n; ++i) v[i] = buf[3 * i + c];
      }
    }
    for (const auto& f : kCommonScalars) read_dataset(g, f.name, n, 1, H5T_NATIVE_DOUBLE, (q.*(f.member)).data());
    for (const auto& f : extras) read_dataset(g, f.name, n, f.components, H5T_NATIVE_DOUBLE, q.field(f.name));
  }

  std::map<std::string, SnapshotAttribute> attributes(const std::string& object) const {
    Hid obj = open_object(object);
    std::map<std::string, SnapshotAttribute> out;
    H5O_info_t info;
    check_status(H5Oget_info(obj.get(), &info), where("cannot inspect '" + object + "'"));
    for (hsize_t k = 0; k < info.num_attrs; ++k) {
      Hid a(check_id(H5Aopen_by_idx(obj.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, H5P_DEFAULT, H5P_DEFAULT),
                     where("cannot open an attribute of '" + object + "'")),
            H5Aclose);
      const ssize_t len = H5Aget_name(a.get(), 0, nullptr);
      std::vector<char> name(static_cast<std::size_t>(std::max<ssize_t>(len, 0)) + 1, '\0');
      H5Aget_name(a.get(), name.size(), name.data());
      const std::string what = "attribute '" + object + "/" + name.data() + "'";
      SnapshotAttribute attr;
      Hid type(H5Aget_type(a.get()), H5Tclose);
      const H5T_class_t cls = H5Tget_class(type.get());
      const std::size_t size = H5Tget_size(type.get());
      if (cls == H5T_STRING) {
        attr.type = "string";
        attr.text = read_string(a.get(), what);
      } else if (cls == H5T_INTEGER || cls == H5T_FLOAT) {
        if (cls == H5T_FLOAT) attr.type = "float" + std::to_string(8 * size);
        else attr.type = std::string(H5Tget_sign(type.get()) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(8 * size);
        Hid space(H5Aget_space(a.get()), H5Sclose);
        attr.values.resize(static_cast<std::size_t>(std::max<hssize_t>(npoints(space.get()), 0)));
        if (!attr.values.empty())
          check_status(H5Aread(a.get(), H5T_NATIVE_DOUBLE, attr.values.data()), where("cannot read " + what));
      } else {
        attr.type = "other";
      }
      out.emplace(name.data(), std::move(attr));
    }
    return out;
  }

 private:
  std::string path_;
  mutable std::string group_name_ = kGas;  // the /PartTypeN being read, for messages
  Hid file_;
};

}  // namespace

// The datasets' bytes (the headers and attributes are small beside them at any useful size).
double h5::snapshot_bytes(const Particles& p, bool every_field) {
  double values = 0;
  for (ParticleType t : all_particle_types) {
    const ParticleSet& q = p.of(t);
    double per = 1 + 3 * 3 + (t == ParticleType::Gas ? 9 : 3);
    for (const auto& f : q.extra_fields())
      if (f.output || every_field) per += f.components;
    values += per * static_cast<double>(q.size());
  }
  return 8 * values + 64 * 1024;
}

namespace {

std::string temporary_name(const std::string& path) {  // rank 0's process: one name for every rank
  return path + ".tmp." + std::to_string(world().broadcast(static_cast<long long>(::getpid())));
}

// Makes the renamed file's contents durable before it replaces the old one.
void sync_file(const std::string& name) {
  const int fd = ::open(name.c_str(), O_RDONLY);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace

// The one unit grammar (unit_grammar.hpp), with the code_* words valued in this run's units.
double unit_cgs_factor(const std::string& unit, const UnitSystem& units) { return parse_unit(unit, &units).cgs; }

bool hdf5_files_left_open() { return files_left_open(); }

std::string snapshot_name(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "snapshot_%04d.h5", index);
  return buf;
}

void write_snapshot(const std::string& path, const Particles& particles, const SnapshotMeta& meta) {
  QuietHdf5 quiet;
  const std::string prefix = "cannot write snapshot '" + path + "': ";
  if (path.empty()) throw Error("cannot write snapshot: empty path");

  // Everything that can be checked before the file exists, so that a refusal leaves nothing.
  check_consistent(particles, prefix);
  check_units_complete(meta.units, prefix);
  std::vector<DatasetInfo> extras;
  for (const auto& f : particles.extra_fields()) {
    if (!f.output && !meta.every_field) continue;
    if (is_fixed_name(f.name)) throw Error(prefix + "registered field '" + f.name + "' clashes with a fixed field");
    DatasetInfo d{f.name, f.components, f.unit, 1.0, f.doc};
    try {
      d.cgs = unit_cgs_factor(f.unit, meta.units);
    } catch (const Error& e) {
      throw Error(prefix + "field '" + f.name + "': " + e.what());
    }
    extras.push_back(std::move(d));
  }
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw Error(prefix + "directory '" + parent.string() + "' does not exist");

  check_room(path, snapshot_bytes(particles, meta.every_field), prefix);

  const std::string tmp = temporary_name(path);
  try {
    SnapshotWriter(path, tmp).write(particles, meta, extras);
  } catch (...) {
    if (world().root()) std::remove(tmp.c_str());
    throw;
  }
  if (world().root()) {  // the file is whole once every rank has closed it
    sync_file(tmp);
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
      const int err = errno;
      std::remove(tmp.c_str());
      throw Error(prefix + "cannot rename '" + tmp + "' to it: " + std::strerror(err));
    }
  }
  world().barrier();
}

SnapshotMeta read_snapshot(const std::string& path, Particles& particles) {
  QuietHdf5 quiet;
  return SnapshotReader(path).read(particles);
}

std::map<std::string, SnapshotAttribute> read_snapshot_attributes(const std::string& path, const std::string& object) {
  QuietHdf5 quiet;
  return SnapshotReader(path).attributes(object);
}

}  // namespace cloudfall::core
