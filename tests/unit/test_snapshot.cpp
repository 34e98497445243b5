// HDF5 snapshots: exact round trip, the GADGET header, units and configuration, atomic writes and
// the error messages (core/src/io/snapshot_hdf5.cpp). The h5py-side check of the same layout is
// tests/unit/python/check_snapshot_h5py.py, which runs the two hidden test cases at the end.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "cloudfall/errors.hpp"
#include "cloudfall_core/snapshot.hpp"
#include "sink_fields.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::Equals;
using cloudfall::Error;
using cloudfall::FieldInfo;
using cloudfall::Particles;
using cloudfall::UnitSystem;
using cloudfall::core::read_snapshot;
using cloudfall::core::read_snapshot_attributes;
using cloudfall::core::SnapshotMeta;
using cloudfall::core::write_snapshot;
namespace fs = std::filesystem;
namespace constants = cloudfall::constants;

namespace {

// A fresh directory under the build tree, removed with everything in it at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    static int count = 0;
    path = fs::path(CLOUDFALL_BINARY_DIR) / "test-tmp" /
           ("snapshot-" + std::to_string(::getpid()) + "-" + std::to_string(count++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
    // test-tmp itself stays: removing it when empty raced with a test in another process creating
    // its own folder inside it (create_directories then failed with ENOENT under ctest -j2).
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(path)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
};

std::vector<double>* fixed_fields(Particles& p, std::size_t k) {
  std::vector<double>* all[] = {&p.x,  &p.y,   &p.z, &p.vx,   &p.vy, &p.vz, &p.ax, &p.ay, &p.az,
                                &p.m, &p.h, &p.rho, &p.u, &p.dudt, &p.P,  &p.cs, &p.T,  &p.phi};
  return k < 18 ? all[k] : nullptr;
}

// Equal bit for bit (so -0.0, NaN and denormals count), which is what a round trip must keep.
bool same_bits(const double* a, const double* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(double)) == 0; }
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && same_bits(a.data(), b.data(), a.size());
}

void declare_test_fields(Particles& p) {
  p.declare({"H2Fraction", 1, "1", "molecular hydrogen fraction", true});
  p.declare({"DustVelocity", 3, "code_velocity", "dust drift velocity", true});
  p.declare({"ScratchWork", 1, "1", "working array, not written", false});
}

// Random values in every field, with awkward ones (extremes, -0, NaN, denormal) at the start.
Particles make_particles(std::size_t n) {
  Particles p;
  declare_test_fields(p);
  p.resize(n);
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) p.id[i] = 5000000000LL + 7 * static_cast<long long>(i);  // beyond int32
  for (std::size_t k = 0; k < 18; ++k)
    for (auto& v : *fixed_fields(p, k)) v = uniform(rng) * std::pow(10.0, 6.0 * uniform(rng));
  for (const char* name : {"H2Fraction", "ScratchWork"})
    for (std::size_t i = 0; i < n; ++i) p.field(name)[i] = uniform(rng);
  for (std::size_t i = 0; i < 3 * n; ++i) p.field("DustVelocity")[i] = uniform(rng);
  if (n >= 4) {
    p.x[0] = std::numeric_limits<double>::max();
    p.y[1] = -0.0;
    p.phi[2] = std::numeric_limits<double>::quiet_NaN();
    p.u[3] = std::numeric_limits<double>::denorm_min();
  }
  p.domain.periodic[0] = true;
  p.domain.periodic[2] = true;
  for (int d = 0; d < 3; ++d) {
    p.domain.lo[d] = -(d + 1.0);
    p.domain.hi[d] = d + 1.0;
  }
  return p;
}

SnapshotMeta make_meta() {
  SnapshotMeta meta;
  meta.time = 0.125;
  meta.step = 1234567890123LL;
  meta.config_yaml = "# resolved configuration\nrun:\n  end_time: 2.0  # Größe\nunits:\n  length: 1 pc\n";
  meta.units = UnitSystem::from_mass_length(constants::M_sun, constants::parsec);
  meta.code_version = "0.1.0-test";
  return meta;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  FAIL("no cloudfall::Error was thrown");
  return "";
}

}  // namespace

TEST_CASE("snapshot: every fixed and registered field round-trips exactly", "[snapshot]") {
  TempDir dir;
  const std::string path = dir.file("snapshot_0003.h5");
  const Particles p = make_particles(257);
  const SnapshotMeta meta = make_meta();
  write_snapshot(path, p, meta);

  Particles q;
  const SnapshotMeta back = read_snapshot(path, q);
  REQUIRE(q.size() == p.size());
  CHECK(q.id == p.id);
  Particles& pm = const_cast<Particles&>(p);
  for (std::size_t k = 0; k < 18; ++k) {
    INFO("fixed field " << k);
    CHECK(same_bits(*fixed_fields(q, k), *fixed_fields(pm, k)));
  }

  // registered fields with output = true, in their order, with their shape, unit and doc
  REQUIRE(q.extra_fields().size() == 2);
  CHECK(q.extra_fields()[0].name == "H2Fraction");
  CHECK(q.extra_fields()[0].components == 1);
  CHECK(q.extra_fields()[0].unit == "1");
  CHECK(q.extra_fields()[0].doc == "molecular hydrogen fraction");
  CHECK(q.extra_fields()[1].name == "DustVelocity");
  CHECK(q.extra_fields()[1].components == 3);
  CHECK(q.extra_fields()[1].unit == "code_velocity");
  CHECK(q.extra_fields()[1].doc == "dust drift velocity");
  CHECK_FALSE(q.has_field("ScratchWork"));
  CHECK(same_bits(q.field("H2Fraction"), p.field("H2Fraction"), p.size()));
  CHECK(same_bits(q.field("DustVelocity"), p.field("DustVelocity"), 3 * p.size()));

  for (int d = 0; d < 3; ++d) {
    CHECK(q.domain.periodic[d] == p.domain.periodic[d]);
    CHECK(q.domain.lo[d] == p.domain.lo[d]);
    CHECK(q.domain.hi[d] == p.domain.hi[d]);
  }

  CHECK(back.time == meta.time);
  CHECK(back.step == meta.step);
  CHECK(back.config_yaml == meta.config_yaml);
  CHECK(back.code_version == meta.code_version);
  CHECK(back.units.mass_g == meta.units.mass_g);
  CHECK(back.units.length_cm == meta.units.length_cm);
  CHECK(back.units.time_s == meta.units.time_s);
  CHECK(back.units.velocity_cm_s == meta.units.velocity_cm_s);
  CHECK(back.units.density_g_cm3 == meta.units.density_g_cm3);
  CHECK(back.units.specific_energy_erg_g == meta.units.specific_energy_erg_g);
  CHECK(back.units.energy_erg == meta.units.energy_erg);
  CHECK(back.units.pressure_dyn_cm2 == meta.units.pressure_dyn_cm2);
  CHECK(back.units.acceleration_cm_s2 == meta.units.acceleration_cm_s2);

  SECTION("into particles that already declare the fields (a restart)") {
    Particles r;
    declare_test_fields(r);
    read_snapshot(path, r);
    CHECK(r.size() == p.size());
    CHECK(same_bits(r.field("DustVelocity"), p.field("DustVelocity"), 3 * p.size()));
    CHECK(r.extra_fields().size() == 3);  // ScratchWork stays declared, zero-filled
    CHECK(r.field("ScratchWork")[0] == 0.0);
  }
}

TEST_CASE("snapshot: an empty particle set round-trips", "[snapshot]") {
  TempDir dir;
  const std::string path = dir.file("empty.h5");
  Particles p;
  declare_test_fields(p);
  write_snapshot(path, p, make_meta());
  Particles q;
  read_snapshot(path, q);
  CHECK(q.size() == 0);
  CHECK(q.has_field("DustVelocity"));
}

// The fields the sink plugin declares on Particles::sinks() (issue 13), and one kept out of snapshots.
void declare_sink_fields(cloudfall::ParticleSet& s) {
  sink_test::declare_sink_fields(s);
  s.declare({"SinkScratch", 1, "1", "working array, not written", false});
}

TEST_CASE("snapshot: sinks (/PartType3) and their registered fields round-trip exactly", "[snapshot]") {
  TempDir dir;
  const std::string path = dir.file("snapshot_0004.h5");
  Particles p = make_particles(16);
  cloudfall::ParticleSet& s = p.sinks();
  declare_sink_fields(s);
  s.resize(3);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (std::size_t i = 0; i < s.size(); ++i) s.id[i] = 9000000000LL + static_cast<long long>(i);
  for (auto* v : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.ax, &s.ay, &s.az, &s.m, &s.h, &s.phi})
    for (double& x : *v) x = uniform(rng);
  for (const auto& f : s.extra_fields())
    for (std::size_t k = 0; k < s.size() * static_cast<std::size_t>(f.components); ++k) s.field(f.name)[k] = uniform(rng);
  write_snapshot(path, p, make_meta());

  const auto header = read_snapshot_attributes(path, "/Header");
  CHECK(header.at("NumPart_ThisFile").values == std::vector<double>{16, 0, 0, 3, 0, 0});
  std::vector<std::pair<std::string, std::string>> units = {
      {"ParticleIDs", "1"}, {"Coordinates", "code_length"}, {"Velocities", "code_velocity"}, {"Masses", "code_mass"}};
  for (const FieldInfo& f : sink_test::sink_fields()) units.emplace_back(f.name, f.unit);
  const UnitSystem u = make_meta().units;
  for (const auto& [name, unit] : units) {
    INFO(name);
    const auto a = read_snapshot_attributes(path, "/PartType3/" + name);
    CHECK(a.at("units").text == unit);
    CHECK(a.at("cgs_conversion_factor").values.at(0) == Approx(cloudfall::core::unit_cgs_factor(unit, u)));
  }
  CHECK(read_snapshot_attributes(path, "/PartType3/Spin").at("description").text == "intrinsic angular momentum");
  CHECK_THROWS_WITH(read_snapshot_attributes(path, "/PartType3/SinkScratch"), Contains("no object"));

  Particles q;
  read_snapshot(path, q);
  const cloudfall::ParticleSet& r = q.sinks();
  REQUIRE(r.size() == 3);
  CHECK(q.size() == 16);
  CHECK(r.id == s.id);
  for (auto f : {&cloudfall::ParticleSet::x, &cloudfall::ParticleSet::y, &cloudfall::ParticleSet::z,
                 &cloudfall::ParticleSet::vx, &cloudfall::ParticleSet::vy, &cloudfall::ParticleSet::vz,
                 &cloudfall::ParticleSet::ax, &cloudfall::ParticleSet::m, &cloudfall::ParticleSet::h,
                 &cloudfall::ParticleSet::phi})
    CHECK(same_bits(r.*f, s.*f));
  REQUIRE(r.extra_fields().size() == 5);  // in their order, SinkScratch left out
  for (std::size_t k = 0; k < 5; ++k) {
    const FieldInfo& a = r.extra_fields()[k];
    const FieldInfo& b = s.extra_fields()[k];
    INFO(b.name);
    CHECK(a.name == b.name);
    CHECK(a.components == b.components);
    CHECK(a.unit == b.unit);
    CHECK(a.doc == b.doc);
    CHECK(same_bits(r.field(a.name), s.field(b.name), r.size() * static_cast<std::size_t>(b.components)));
  }
  CHECK_FALSE(q.has_field("AccretionRadius"));  // sink fields stay on the sinks

  SECTION("no sinks: the counts say 0 and there is no /PartType3, whatever the sink set declares") {
    Particles none = make_particles(16);
    declare_sink_fields(none.sinks());
    const std::string empty = dir.file("snapshot_0005.h5");
    write_snapshot(empty, none, make_meta());
    CHECK(read_snapshot_attributes(empty, "/Header").at("NumPart_Total").values == std::vector<double>{16, 0, 0, 0, 0, 0});
    CHECK_THROWS_WITH(read_snapshot_attributes(empty, "/PartType3"), Contains("no object"));
    Particles back;
    declare_sink_fields(back.sinks());  // a restart whose sink module declared them
    read_snapshot(empty, back);
    CHECK(back.size() == 16);
    CHECK(back.sinks().empty());
    CHECK(back.sinks().extra_fields().size() == 6);
  }
}

TEST_CASE("snapshot: /Header carries the GADGET attributes", "[snapshot]") {
  TempDir dir;
  const std::string path = dir.file("snapshot_0000.h5");
  const Particles p = make_particles(12);
  const SnapshotMeta meta = make_meta();
  write_snapshot(path, p, meta);
  const auto h = read_snapshot_attributes(path, "/Header");

  const auto expect = [&](const std::string& name, const std::string& type, const std::vector<double>& values) {
    INFO("/Header/" << name);
    REQUIRE(h.count(name) == 1);
    CHECK(h.at(name).type == type);
    CHECK(h.at(name).values == values);
  };
  expect("Time", "float64", {0.125});
  expect("NumPart_ThisFile", "int32", {12, 0, 0, 0, 0, 0});
  expect("NumPart_Total", "uint32", {12, 0, 0, 0, 0, 0});
  expect("NumPart_Total_HighWord", "uint32", {0, 0, 0, 0, 0, 0});
  expect("MassTable", "float64", {0, 0, 0, 0, 0, 0});
  expect("NumFilesPerSnapshot", "int32", {1});
  expect("BoxSize", "float64", {6.0});  // periodic: the longest side, hi - lo = 6 in z
  expect("Redshift", "float64", {0});
  expect("Omega0", "float64", {0});
  expect("OmegaLambda", "float64", {0});
  expect("HubbleParam", "float64", {1});
  for (const char* flag : {"Flag_Sfr", "Flag_Cooling", "Flag_StellarAge", "Flag_Metals", "Flag_Feedback"})
    expect(flag, "int32", {0});
  expect("Flag_DoublePrecision", "int32", {1});
  expect("Step", "int64", {1234567890123.0});
  expect("Periodic", "int32", {1, 0, 1});
  expect("DomainLeftEdge", "float64", {-1, -2, -3});
  expect("DomainRightEdge", "float64", {1, 2, 3});
  REQUIRE(h.count("CodeVersion") == 1);
  CHECK(h.at("CodeVersion").type == "string");
  CHECK(h.at("CodeVersion").text == "0.1.0-test");
  CHECK(h.count("Code") == 0);  // yt reads a string "Code" as SWIFT's marker

  SECTION("without a periodic domain, BoxSize encloses every particle") {
    Particles open;
    open.resize(3);
    open.x = {-4.0, 1.0, 0.5};
    open.y = {0.0, 2.5, -1.0};
    open.z = {0.0, 0.0, 3.0};
    write_snapshot(path, open, meta);
    const double box = read_snapshot_attributes(path, "/Header").at("BoxSize").values.at(0);
    CHECK(box / 2 > 4.0);
    CHECK(box < 10.0);
  }
}

TEST_CASE("snapshot: dataset units, /Units and /Config", "[snapshot]") {
  TempDir dir;
  const std::string path = dir.file("snapshot_0001.h5");
  const SnapshotMeta meta = make_meta();
  const UnitSystem& u = meta.units;
  write_snapshot(path, make_particles(8), meta);

  struct Expected {
    const char* dataset;
    const char* unit;
    double cgs;
  };
  const Expected expected[] = {
      {"Coordinates", "code_length", u.length_cm},
      {"Velocities", "code_velocity", u.velocity_cm_s},
      {"Acceleration", "code_acceleration", u.acceleration_cm_s2},
      {"Masses", "code_mass", u.mass_g},
      {"ParticleIDs", "1", 1.0},
      {"SmoothingLength", "code_length", u.length_cm},
      {"Density", "code_density", u.density_g_cm3},
      {"InternalEnergy", "code_specific_energy", u.specific_energy_erg_g},
      {"Pressure", "code_pressure", u.pressure_dyn_cm2},
      {"Temperature", "K", 1.0},
      {"Potential", "code_specific_energy", u.specific_energy_erg_g},
      {"SoundSpeed", "code_velocity", u.velocity_cm_s},
      {"InternalEnergyRate", "code_specific_energy/code_time", u.specific_energy_erg_g / u.time_s},
      {"H2Fraction", "1", 1.0},
      {"DustVelocity", "code_velocity", u.velocity_cm_s},
  };
  for (const auto& e : expected) {
    INFO("/PartType0/" << e.dataset);
    const auto a = read_snapshot_attributes(path, std::string("/PartType0/") + e.dataset);
    REQUIRE(a.count("units") == 1);
    CHECK(a.at("units").type == "string");
    CHECK(a.at("units").text == e.unit);
    REQUIRE(a.count("cgs_conversion_factor") == 1);
    CHECK(a.at("cgs_conversion_factor").values.at(0) == Approx(e.cgs).epsilon(1e-15));
    REQUIRE(a.count("description") == 1);
    CHECK_FALSE(a.at("description").text.empty());
  }
  CHECK(read_snapshot_attributes(path, "/PartType0/H2Fraction").at("description").text ==
        "molecular hydrogen fraction");
  CHECK_THROWS_WITH(read_snapshot_attributes(path, "/PartType0/ScratchWork"), Contains("no object"));

  const auto units = read_snapshot_attributes(path, "/Units");
  const std::pair<const char*, double> unit_values[] = {
      {"mass_g", u.mass_g},
      {"length_cm", u.length_cm},
      {"time_s", u.time_s},
      {"velocity_cm_s", u.velocity_cm_s},
      {"density_g_cm3", u.density_g_cm3},
      {"specific_energy_erg_g", u.specific_energy_erg_g},
      {"energy_erg", u.energy_erg},
      {"pressure_dyn_cm2", u.pressure_dyn_cm2},
      {"acceleration_cm_s2", u.acceleration_cm_s2},
      {"UnitLength_in_cm", constants::parsec},
      {"UnitMass_in_g", constants::M_sun},
      {"UnitVelocity_in_cm_per_s", u.velocity_cm_s},
      {"UnitTime_in_s", u.time_s},
      {"UnitEnergy_in_cgs", u.energy_erg},
      {"UnitDensity_in_cgs", u.density_g_cm3},
      {"UnitPressure_in_cgs", u.pressure_dyn_cm2},
  };
  for (const auto& [name, value] : unit_values) {
    INFO("/Units/" << name);
    REQUIRE(units.count(name) == 1);
    CHECK(units.at(name).values == std::vector<double>{value});
  }

  const auto config = read_snapshot_attributes(path, "/Config");
  REQUIRE(config.count("yaml") == 1);
  CHECK(config.at("yaml").text == meta.config_yaml);
}

TEST_CASE("snapshot: unit words convert to cgs", "[snapshot]") {
  const UnitSystem u = UnitSystem::from_mass_length(constants::M_sun, constants::parsec);
  using cloudfall::core::unit_cgs_factor;
  CHECK(unit_cgs_factor("", u) == 1.0);
  CHECK(unit_cgs_factor("1", u) == 1.0);
  CHECK(unit_cgs_factor("K", u) == 1.0);
  CHECK(unit_cgs_factor("code_length", u) == u.length_cm);
  CHECK(unit_cgs_factor("code_specific_energy/code_time", u) == Approx(u.specific_energy_erg_g / u.time_s));
  CHECK(unit_cgs_factor("code_mass / code_length^3", u) == Approx(u.density_g_cm3));
  CHECK(unit_cgs_factor("code_length**3 code_mass^-1", u) == Approx(1 / u.density_g_cm3));
  CHECK(unit_cgs_factor("km/s", u) == Approx(1e5));
  CHECK(unit_cgs_factor("cm^-3", u) == 1.0);
  CHECK(unit_cgs_factor("Msun/yr", u) == Approx(constants::M_sun / constants::year));
  CHECK_THROWS_WITH(unit_cgs_factor("furlong/fortnight", u), Contains("unknown word 'furlong'"));
  CHECK_THROWS_WITH(unit_cgs_factor("cm^x", u), Contains("bad power 'x'"));
}

TEST_CASE("snapshot: writes are atomic and failures leave nothing behind", "[snapshot]") {
  TempDir dir;
  const std::string path = dir.file("snapshot_0002.h5");
  SnapshotMeta meta = make_meta();
  write_snapshot(path, make_particles(16), meta);
  meta.time = 0.5;
  write_snapshot(path, make_particles(16), meta);  // replaces the first
  CHECK(dir.entries() == std::vector<std::string>{"snapshot_0002.h5"});
  Particles q;
  CHECK(read_snapshot(path, q).time == 0.5);

  SECTION("into a directory that does not exist") {
    const std::string missing = dir.file("no-such-dir/snapshot_0000.h5");
    const std::string what = error_of([&] { write_snapshot(missing, make_particles(4), meta); });
    CHECK_THAT(what, Contains("cannot write snapshot '" + missing + "'"));
    CHECK_THAT(what, Contains("does not exist"));
    CHECK_FALSE(fs::exists(dir.path / "no-such-dir"));
  }
  SECTION("onto a path that is a non-empty directory (the rename fails)") {
    fs::create_directories(dir.path / "occupied" / "inside");
    const std::string target = dir.file("occupied");
    const std::string what = error_of([&] { write_snapshot(target, make_particles(4), meta); });
    CHECK_THAT(what, Contains("cannot write snapshot '" + target + "'"));
    CHECK(dir.entries() == std::vector<std::string>{"occupied", "snapshot_0002.h5"});
  }
  SECTION("a registered field with an unknown unit") {
    Particles p = make_particles(4);
    p.declare({"Odd", 1, "furlong", "field in an unknown unit", true});
    p.resize(4);
    const std::string what = error_of([&] { write_snapshot(path, p, meta); });
    CHECK_THAT(what, Contains(path));
    CHECK_THAT(what, Contains("field 'Odd'"));
    CHECK_THAT(what, Contains("furlong"));
    CHECK(dir.entries() == std::vector<std::string>{"snapshot_0002.h5"});
    Particles r;
    CHECK(read_snapshot(path, r).time == 0.5);  // the earlier snapshot is untouched
  }
  SECTION("an incomplete unit system") {
    SnapshotMeta bad = meta;
    bad.units = UnitSystem{};  // time_s etc. left 0
    const std::string what = error_of([&] { write_snapshot(dir.file("x.h5"), make_particles(4), bad); });
    CHECK_THAT(what, Contains("unit system is incomplete"));
    CHECK(dir.entries() == std::vector<std::string>{"snapshot_0002.h5"});
  }
  SECTION("particle arrays of inconsistent length") {
    Particles p = make_particles(4);
    p.rho.pop_back();
    CHECK_THAT(error_of([&] { write_snapshot(dir.file("x.h5"), p, meta); }), Contains("'rho' has 3 values"));
    CHECK(dir.entries() == std::vector<std::string>{"snapshot_0002.h5"});
  }
}

TEST_CASE("snapshot: reading a missing or non-HDF5 file fails clearly", "[snapshot]") {
  TempDir dir;
  Particles p;
  const std::string missing = dir.file("snapshot_0099.h5");
  CHECK_THAT(error_of([&] { read_snapshot(missing, p); }),
             Equals("cannot open snapshot '" + missing + "': no such file"));

  const std::string text = dir.file("notes.h5");
  std::ofstream(text) << "this is not HDF5\n";
  CHECK_THAT(error_of([&] { read_snapshot(text, p); }),
             Equals("cannot open snapshot '" + text + "': not an HDF5 file"));

  const std::string empty = dir.file("empty.h5");
  std::ofstream{empty};
  CHECK_THAT(error_of([&] { read_snapshot(empty, p); }), Contains("not an HDF5 file"));

  CHECK_THAT(error_of([&] { read_snapshot(dir.path.string(), p); }), Contains("is a directory"));

  const std::string good = dir.file("good.h5");
  write_snapshot(good, make_particles(4), make_meta());
  CHECK_THAT(error_of([&] { read_snapshot_attributes(good, "/Nope/Header"); }),
             Equals("snapshot '" + good + "': no object '/Nope/Header'"));
}

// ---------------------------------------------------------------------------------------------
// Hidden: run by tests/unit/python/check_snapshot_h5py.py, never by the default test run.

// Writes a small snapshot with values the Python check recomputes, to $CLOUDFALL_SNAPSHOT_FIXTURE.
TEST_CASE("snapshot: write the fixture for the h5py check", "[.][snapshot-fixture]") {
  const char* out = std::getenv("CLOUDFALL_SNAPSHOT_FIXTURE");
  REQUIRE(out != nullptr);
  Particles p;
  p.declare({"H2Fraction", 1, "1", "molecular hydrogen fraction", true});
  p.declare({"DustVelocity", 3, "code_velocity", "dust drift velocity", true});
  const std::size_t n = 5;
  p.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double i = static_cast<double>(k);
    p.id[k] = 100 + static_cast<long long>(k);
    p.x[k] = 0.1 * i, p.y[k] = -0.2 * i, p.z[k] = 0.3 * i;
    p.vx[k] = 0.01 * i, p.vy[k] = 0.02 * i, p.vz[k] = 0.03 * i;
    p.ax[k] = -i, p.ay[k] = 2.0 * i, p.az[k] = -3.0 * i;
    p.m[k] = 0.2;
    p.h[k] = 0.05 * (i + 1.0);
    p.rho[k] = 1.0 + i;
    p.u[k] = 2.0 + i;
    p.dudt[k] = -0.1 * i;
    p.P[k] = 3.0 + i;
    p.cs[k] = 0.5 + i;
    p.T[k] = 10.0 * (i + 1.0);
    p.phi[k] = -1.0 - i;
    p.field("H2Fraction")[k] = 0.1 * i;
    p.field("DustVelocity")[3 * k + 0] = i;
    p.field("DustVelocity")[3 * k + 1] = -i;
    p.field("DustVelocity")[3 * k + 2] = 0.5 * i;
  }
  SnapshotMeta meta;
  meta.time = 0.25;
  meta.step = 42;
  meta.config_yaml = "run:\n  end_time: 1.0\n";
  meta.units = UnitSystem::from_mass_length(constants::M_sun, constants::parsec);
  meta.code_version = "fixture";
  write_snapshot(out, p, meta);
}

// Reads $CLOUDFALL_SNAPSHOT_FIXTURE and expects an error containing $CLOUDFALL_SNAPSHOT_EXPECT_ERROR.
TEST_CASE("snapshot: reading a damaged fixture fails clearly", "[.][snapshot-read-error]") {
  const char* in = std::getenv("CLOUDFALL_SNAPSHOT_FIXTURE");
  const char* expected = std::getenv("CLOUDFALL_SNAPSHOT_EXPECT_ERROR");
  REQUIRE(in != nullptr);
  REQUIRE(expected != nullptr);
  Particles p;
  CHECK_THAT(error_of([&] { read_snapshot(in, p); }), Contains(expected));
}
