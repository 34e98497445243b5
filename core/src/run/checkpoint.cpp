#include "checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "../io/hdf5_support.hpp"
#include "cloudfall/comm.hpp"
#include "cloudfall/errors.hpp"
#include "cloudfall_core/snapshot.hpp"
#include "core_driver.hpp"

namespace cloudfall::core {

using namespace h5;

namespace {

constexpr const char* kGroup = "/Checkpoint";

void text_attr(hid_t obj, const char* name, const std::string& v, const std::string& what) {
  Hid type = vlen_string_type();
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  Hid a(check_id(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), "cannot write " + what),
        H5Aclose);
  const char* s = v.c_str();
  check_status(H5Awrite(a.get(), type.get(), &s), "cannot write " + what);
}

class RecordWriter {
 public:
  explicit RecordWriter(std::string where) : where_(std::move(where)) {}

  void write(hid_t group, const ModuleState& r) {
    int k = 0;
    for (const auto& [key, value] : r.values()) {
      char name[16];
      std::snprintf(name, sizeof name, "v%04d", k++);
      std::visit([&](const auto& v) { write_value(group, name, key, v); }, value);
    }
  }

 private:
  void dataset(hid_t group, const char* name, const std::string& key, const char* kind, hid_t file_type,
               hid_t mem_type, const void* data, bool scalar, hsize_t n) {
    const std::string what = where_ + " record '" + key + "'";
    Hid space(check_id(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), "cannot make " + what),
              H5Sclose);
    Hid d(check_id(H5Dcreate2(group, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   "cannot create " + what),
          H5Dclose);
    if (scalar || n > 0)
      check_status(H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "cannot write " + what);
    text_attr(d.get(), "key", key, what);
    text_attr(d.get(), "kind", kind, what);
  }
  void write_value(hid_t g, const char* name, const std::string& key, long long v) {
    const std::int64_t x = v;
    dataset(g, name, key, "integer", H5T_STD_I64LE, H5T_NATIVE_INT64, &x, true, 0);
  }
  void write_value(hid_t g, const char* name, const std::string& key, double v) {
    dataset(g, name, key, "real", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, true, 0);
  }
  void write_value(hid_t g, const char* name, const std::string& key, const std::string& v) {
    dataset(g, name, key, "text", H5T_STD_U8LE, H5T_NATIVE_UINT8, v.data(), false, v.size());
  }
  void write_value(hid_t g, const char* name, const std::string& key, const std::vector<double>& v) {
    dataset(g, name, key, "reals", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), false, v.size());
  }
  void write_value(hid_t g, const char* name, const std::string& key, const std::vector<long long>& v) {
    const std::vector<std::int64_t> x(v.begin(), v.end());
    dataset(g, name, key, "integers", H5T_STD_I64LE, H5T_NATIVE_INT64, x.data(), false, x.size());
  }
  std::string where_;
};

std::string read_text_attr(hid_t obj, const char* name, const std::string& what) {
  if (H5Aexists(obj, name) <= 0) throw Error(what + " has no attribute '" + name + "'");
  Hid a(check_id(H5Aopen(obj, name, H5P_DEFAULT), "cannot read " + what), H5Aclose);
  Hid type = vlen_string_type();
  char* s = nullptr;
  check_status(H5Aread(a.get(), type.get(), &s), "cannot read " + what);
  std::string out = s ? s : "";
  H5free_memory(s);
  return out;
}

// Names of the children of a group, in name order.
std::vector<std::string> children(hid_t group, const std::string& what) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  check_status(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &idx,
                          [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
                            static_cast<std::vector<std::string>*>(out)->push_back(name);
                            return 0;
                          },
                          &names),
               "cannot list " + what);
  return names;
}

ModuleState read_record(hid_t group, const std::string& where) {
  ModuleState r;
  for (const auto& name : children(group, where)) {
    Hid d(check_id(H5Dopen2(group, name.c_str(), H5P_DEFAULT), "cannot open " + where + "/" + name), H5Dclose);
    const std::string key = read_text_attr(d.get(), "key", where + "/" + name);
    const std::string kind = read_text_attr(d.get(), "kind", where + "/" + name);
    const std::string what = where + " record '" + key + "'";
    Hid space(H5Dget_space(d.get()), H5Sclose);
    const hssize_t np = H5Sget_simple_extent_npoints(space.get());
    if (np < 0) fail("cannot read " + what);
    const std::size_t n = static_cast<std::size_t>(np);
    auto read = [&](hid_t mem, void* out) {
      if (n > 0) check_status(H5Dread(d.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, out), "cannot read " + what);
    };
    if (kind == "integer" || kind == "integers") {
      std::vector<std::int64_t> v(n);
      read(H5T_NATIVE_INT64, v.data());
      if (kind == "integer") {
        if (n != 1) throw Error(what + " is not one integer");
        r.put(key, static_cast<long long>(v[0]));
      } else {
        r.put(key, std::vector<long long>(v.begin(), v.end()));
      }
    } else if (kind == "real" || kind == "reals") {
      std::vector<double> v(n);
      read(H5T_NATIVE_DOUBLE, v.data());
      if (kind == "real") {
        if (n != 1) throw Error(what + " is not one real");
        r.put(key, v[0]);
      } else {
        r.put(key, v);
      }
    } else if (kind == "text") {
      std::string v(n, '\0');
      read(H5T_NATIVE_UINT8, v.data());
      r.put(key, v);
    } else {
      throw Error(what + " has an unknown kind '" + kind + "'");
    }
  }
  return r;
}

Hid make_group(hid_t parent, const char* name, const std::string& what) {
  return Hid(check_id(H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "cannot create " + what),
             H5Gclose);
}

Hid open_group(hid_t parent, const char* name, const std::string& what) {
  if (H5Lexists(parent, name, H5P_DEFAULT) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw Error("it has no group " + what + " (a snapshot, not a checkpoint?)");
  }
  return Hid(check_id(H5Gopen2(parent, name, H5P_DEFAULT), "cannot open " + what), H5Gclose);
}

void int_attr(hid_t obj, const char* name, long long v, const std::string& what) {
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  Hid a(check_id(H5Acreate2(obj, name, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), "cannot write " + what),
        H5Aclose);
  const std::int64_t x = v;
  check_status(H5Awrite(a.get(), H5T_NATIVE_INT64, &x), "cannot write " + what);
}


// Adds the /Checkpoint group to the (temporary) snapshot file at `file_name`.
void append_checkpoint_group(const std::string& file_name, const Checkpoint& c) {
  Hid file(H5Fopen(file_name.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), close_file);
  if (!file.valid()) fail("cannot reopen '" + file_name + "'");
  Hid g = make_group(file.get(), kGroup, "/Checkpoint");
  int_attr(g.get(), "FormatVersion", c.format, "/Checkpoint/FormatVersion");
  text_attr(g.get(), "CodeVersion", c.code_version, "/Checkpoint/CodeVersion");
  {
    Hid core = make_group(g.get(), "Core", "/Checkpoint/Core");
    RecordWriter("/Checkpoint/Core").write(core.get(), c.core);
  }
  {
    Hid m = make_group(g.get(), "Metrics", "/Checkpoint/Metrics");
    RecordWriter("/Checkpoint/Metrics").write(m.get(), c.metrics);
  }
  Hid mods = make_group(g.get(), "Modules", "/Checkpoint/Modules");
  for (std::size_t k = 0; k < c.modules.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%02zu", k);
    const std::string gname = std::string(name) + "_" + c.modules[k].plugin;
    const std::string what = "/Checkpoint/Modules/" + gname;
    Hid mg = make_group(mods.get(), gname.c_str(), what);
    text_attr(mg.get(), "role", c.modules[k].role, what);
    text_attr(mg.get(), "plugin", c.modules[k].plugin, what);
    RecordWriter(what).write(mg.get(), c.modules[k].state);
  }
  mods.reset();
  g.reset();
  check_status(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "cannot flush '" + file_name + "'");
  check_status(file.close(), "cannot close '" + file_name + "'");
}

void sync_file(const std::string& name) {
  const int fd = ::open(name.c_str(), O_RDONLY);
  if (fd < 0) throw Error("cannot reopen '" + name + "': " + std::strerror(errno));
  const int r = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (r != 0) throw Error("cannot flush '" + name + "' to disk: " + std::strerror(err));
}

}  // namespace

std::vector<CheckpointModule> save_module_states(const ModuleSet& ms, const State& s) {
  std::vector<CheckpointModule> out;
  for (const auto& lm : ms.modules) {
    CheckpointModule m{lm.role, lm.name(), {}};
    stage(lm.name(), "save_state", s, [&] { lm.get()->save_state(m.state); });
    out.push_back(std::move(m));
  }
  return out;
}

std::string checkpoint_name(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "checkpoint_%04d.h5", index);
  return buf;
}

namespace {

constexpr const char* kParticleMarker = "__particles__.";  // a record's per-particle entry: its field

std::string entry_field(std::size_t module, const std::string& key) {
  char b[32];
  std::snprintf(b, sizeof b, "%02zu_", module);
  return std::string("CheckpointRecord") + b + key;
}

}  // namespace

bool move_entries_to_fields(Checkpoint& c, Particles& copy, const Particles& particles) {
  bool any = false;
  for (std::size_t k = 0; k < c.modules.size(); ++k) {
    ModuleState& st = c.modules[k].state;
    const auto entries = st.particle_entries();  // a copy: the loop erases
    for (const auto& [key, e] : entries) {
      if (!any) copy = particles;
      any = true;
      const std::vector<double> v = st.reals(key);
      ParticleSet& q = copy.of(e.type);
      const bool empty = world().max(static_cast<long long>(v.size())) == 0;
      if (!empty && v.size() != q.size() * static_cast<std::size_t>(e.components))
        throw Error("module '" + c.modules[k].plugin + "' saved " + std::to_string(v.size()) + " values as the " +
                    particle_type_name(e.type) + " entry '" + key + "' of " + std::to_string(q.size()) + " particles");
      const std::string field = entry_field(k, key);
      st.erase(key);
      st.put(kParticleMarker + key, empty ? std::string("- 0 -")
                                          : std::to_string(static_cast<int>(e.type)) + " " +
                                                std::to_string(e.components) + " " + field);
      if (empty) continue;
      const FieldHandle h = q.declare({field, e.components, "1", "checkpoint: module record entry", false});
      std::copy(v.begin(), v.end(), q.data(h));
    }
  }
  return any;
}


void write_checkpoint(const std::string& path, const Particles& particles, const Checkpoint& checkpoint) {
  const Comm& w = world();
  const std::string tmp = path + ".tmp." + std::to_string(w.broadcast(static_cast<long long>(::getpid())));
  Checkpoint c = checkpoint;
  Particles copy;
  const bool moved = move_entries_to_fields(c, copy, particles);
  const Particles& out = moved ? copy : particles;
  SnapshotMeta meta;
  meta.time = c.core.real("time");
  meta.step = c.core.integer("step");
  meta.config_yaml = c.config_yaml;
  meta.units = c.units;
  meta.code_version = c.code_version;
  meta.every_field = true;
  double record_bytes = 0;
  for (const auto& m : c.modules)
    for (const auto& [key, v] : m.state.values()) {
      if (auto r = std::get_if<std::vector<double>>(&v)) record_bytes += 8.0 * r->size();
      if (auto t = std::get_if<std::string>(&v)) record_bytes += t->size();
    }
  check_room(path, snapshot_bytes(out, true) + record_bytes, "cannot write checkpoint '" + path + "': ");
  try {
    write_snapshot(tmp, out, meta);  // itself atomic: tmp appears whole or not at all (every rank's part)
    if (w.root()) {  // the records: rank 0's (the same on every rank, docs/mpi.md §1)
      QuietHdf5 quiet;
      try {
        append_checkpoint_group(tmp, c);
      } catch (const Error& e) {
        throw Error("cannot write checkpoint '" + path + "': " + e.what());
      }
      sync_file(tmp);
    }
  } catch (...) {
    if (w.root()) std::remove(tmp.c_str());
    throw;
  }
  if (w.root() && std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw Error("cannot write checkpoint '" + path + "': cannot rename '" + tmp + "' to it: " + std::strerror(err));
  }
  w.barrier();
}

void take_particle_entries(Checkpoint& c, Particles& particles, const std::string& path) {
  for (auto& m : c.modules) {
    std::vector<std::string> markers;
    for (const auto& [key, v] : m.state.values())
      if (key.rfind(kParticleMarker, 0) == 0) markers.push_back(key);
    for (const std::string& marker : markers) {
      const std::string key = marker.substr(std::string(kParticleMarker).size());
      std::istringstream is(m.state.text(marker));
      std::string type_text, field;
      int components = 0;
      is >> type_text >> components >> field;
      m.state.erase(marker);
      if (type_text == "-") {
        m.state.put(key, std::vector<double>{});
        continue;
      }
      const int t = std::atoi(type_text.c_str());
      if (!is || t < 0 || t >= particle_type_count || components < 1)
        throw Error("checkpoint '" + path + "': module '" + m.plugin + "' record '" + marker + "' is malformed");
      const auto type = static_cast<ParticleType>(t);
      ParticleSet& q = particles.of(type);
      if (!q.has_field(field))
        throw Error("checkpoint '" + path + "': no " + particle_type_name(type) + " field '" + field +
                    "' for module '" + m.plugin + "' record '" + key + "'");
      const double* d = q.field(field);
      m.state.put_particles(key, type, std::vector<double>(d, d + q.size() * static_cast<std::size_t>(components)),
                            components);
      q.remove_field(field);
    }
  }
}

Checkpoint read_checkpoint(const std::string& path, Particles& particles) {
  Checkpoint c;
  const SnapshotMeta meta = read_snapshot(path, particles);
  c.config_yaml = meta.config_yaml;
  c.units = meta.units;
  QuietHdf5 quiet;
  const std::string prefix = "checkpoint '" + path + "': ";
  try {
    Hid file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) fail("cannot open it");
    Hid g = open_group(file.get(), kGroup, "/Checkpoint");
    {
      if (H5Aexists(g.get(), "FormatVersion") <= 0) throw Error("no /Checkpoint/FormatVersion");
      Hid a(check_id(H5Aopen(g.get(), "FormatVersion", H5P_DEFAULT), "cannot read /Checkpoint/FormatVersion"),
            H5Aclose);
      std::int64_t v = 0;
      check_status(H5Aread(a.get(), H5T_NATIVE_INT64, &v), "cannot read /Checkpoint/FormatVersion");
      c.format = static_cast<int>(v);
    }
    c.code_version = read_text_attr(g.get(), "CodeVersion", "/Checkpoint");
    if (c.format != kCheckpointFormat) return c;  // the caller refuses it, naming both versions
    {
      Hid core = open_group(g.get(), "Core", "/Checkpoint/Core");
      c.core = read_record(core.get(), "/Checkpoint/Core");
    }
    {
      Hid m = open_group(g.get(), "Metrics", "/Checkpoint/Metrics");
      c.metrics = read_record(m.get(), "/Checkpoint/Metrics");
    }
    Hid mods = open_group(g.get(), "Modules", "/Checkpoint/Modules");
    for (const auto& name : children(mods.get(), "/Checkpoint/Modules")) {
      const std::string what = "/Checkpoint/Modules/" + name;
      Hid mg = open_group(mods.get(), name.c_str(), what);
      CheckpointModule m;
      m.role = read_text_attr(mg.get(), "role", what);
      m.plugin = read_text_attr(mg.get(), "plugin", what);
      m.state = read_record(mg.get(), what);
      c.modules.push_back(std::move(m));
    }
  } catch (const Error& e) {
    throw Error(prefix + e.what());
  }
  return c;
}

}  // namespace cloudfall::core
