// cloudfall's own snapshots: a short run's last snapshot read back bit for bit, a run restarted from
// it, the other particle types, registered fields and the periodic domain in other units, and the
// IDs of a snapshot beside another initial_conditions section.
#include <catch2/catch.hpp>

#include <cloudfall/testing.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "cloudfall_core/run_log.hpp"
#include "cloudfall_core/simulation.hpp"
#include "cloudfall_core/snapshot.hpp"
#include "snapshot_ic.hpp"
#include "snapshot_test_support.hpp"

using namespace cloudfall;
using namespace snapshot_test;
namespace fs = std::filesystem;

namespace {

const fs::path kWork = fs::path(CLOUDFALL_BINARY_DIR) / "tests" / "ic_snapshot";

// Runs `body` (a run file without its output section) into kWork/name; returns the folder.
fs::path run(const std::string& name, const std::string& body) {
  const fs::path dir = kWork / name;
  fs::remove_all(dir);
  fs::create_directories(kWork);
  const fs::path file = kWork / (name + ".yaml");
  std::ofstream(file) << body << "output: {dir: " << dir.string() << ", snapshot_interval: 0}\n";
  core::RunOptions o;
  o.config_file = file.string();
  o.quiet = true;
  const int status = core::run_simulation(o);
  REQUIRE((status == 0 || status == 4));  // 4: stopped at run.max_steps before run.end_time
  return dir;
}

const std::string kPhysics =
    "units: {mass: 1.0e4 Msun, length: 12.6 pc}\n"
    "eos: {plugin: ideal_gas}\n"
    "hydro: {plugin: sph}\n"
    "gravity: {plugin: direct, softening: 0.02}\n";

// The source run: a random sphere, three steps; its last snapshot is snapshot_0001.h5.
const fs::path& source_snapshot() {
  static const fs::path last =
      run("source", kPhysics +
                        "run: {max_steps: 3, dt_max: 0.002, seed: 3}\n"
                        "initial_conditions: {plugin: random_sphere, particles: 300, temperature: 20 K}\n") /
      "snapshot_0001.h5";
  return last;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

bool all_nan(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isnan(x); });
}

Particles read(const fs::path& file, UnitSystem* units = nullptr) {
  Particles p;
  const core::SnapshotMeta meta = core::read_snapshot(file.string(), p);
  if (units) *units = meta.units;
  return p;
}

}  // namespace

TEST_CASE("round trip: a run's last snapshot comes back bit for bit", "[ic_snapshot]") {
  UnitSystem units;
  const Particles ref = read(source_snapshot(), &units);
  REQUIRE(ref.size() == 300);
  Loaded l;
  load(l, {{"file", source_snapshot().string()}}, units);
  const Particles& p = l.state.particles;
  CHECK(p.id == ref.id);
  for (auto field : {&ParticleSet::x, &ParticleSet::y, &ParticleSet::z, &ParticleSet::vx, &ParticleSet::vy,
                     &ParticleSet::vz, &ParticleSet::m, &ParticleSet::h})
    CHECK(same_bits(p.*field, ref.*field));
  CHECK(same_bits(p.u, ref.u));
  CHECK(same_bits(p.rho, ref.rho));
  CHECK(all_nan(p.T));  // u wins; the EOS sets T
  CHECK(l.log.says("(cloudfall, units from /Units"));
  CHECK(l.log.says("h as stored"));

  Loaded by_T;
  load(by_T, {{"file", source_snapshot().string()}, {"thermal", std::string("temperature")}}, units);
  CHECK(same_bits(by_T.state.particles.T, ref.T));
  CHECK(all_nan(by_T.state.particles.u));
}

TEST_CASE("round trip: a run restarts from its last snapshot (path relative to the run file)", "[ic_snapshot]") {
  const Particles last = read(source_snapshot());
  const fs::path restart = run("restart", kPhysics +
                                              "run: {max_steps: 2, dt_max: 0.002}\n"
                                              "initial_conditions: {plugin: snapshot, file: source/snapshot_0001.h5}\n");
  const Particles first = read(restart / "snapshot_0000.h5");
  CHECK(first.id == last.id);
  for (auto field : {&ParticleSet::x, &ParticleSet::y, &ParticleSet::z, &ParticleSet::vx, &ParticleSet::vy,
                     &ParticleSet::vz, &ParticleSet::m})
    CHECK(same_bits(first.*field, last.*field));
  CHECK(same_bits(first.u, last.u));  // ideal gas: u given, T follows
  CHECK(fs::exists(restart / "snapshot_0001.h5"));
}

TEST_CASE("cloudfall layout: other types, registered fields and the domain, into other units", "[ic_snapshot]") {
  const UnitSystem A = UnitSystem::from_mass_length(1e4 * constants::M_sun, 12.6 * constants::parsec);
  const UnitSystem B = UnitSystem::from_mass_length(3e3 * constants::M_sun, 2.0 * constants::parsec);
  const FieldInfo tracer{"Tracer", 1, "K", "a temperature-like tracer", true};
  const FieldInfo spin{"Spin", 3, "code_velocity", "a velocity-like vector", true};
  Particles src;
  src.declare(tracer);
  src.of(ParticleType::Sink).declare(spin);
  {
    ParticleBuilder b(src);
    for (int i = 0; i < 5; ++i) {
      const std::size_t k = b.add(Vec3(-0.9 + 0.4 * i, 0.1 * i, -0.2), Vec3(0.1, -0.2 * i, 0.3), 0.2, 15.0 + i, 0.5 + i);
      src.h[k] = 0.05 + 0.01 * i;
      src.rho[k] = 1.0 + i;
      src.field("Tracer")[k] = 100.0 + i;
    }
    for (int i = 0; i < 2; ++i) {
      const std::size_t k = b.add_particle(ParticleType::Sink, Vec3(0.3 * i, 2.0, 0.0), Vec3(0, 0.5, 0), 0.5, 0.01 * (i + 1));
      for (int c = 0; c < 3; ++c) src.sinks().field("Spin")[3 * k + c] = 0.1 * (c + 1) + i;
    }
  }
  src.domain.periodic[0] = true, src.domain.lo[0] = -1.0, src.domain.hi[0] = 1.0;
  fs::create_directories(kWork);
  const fs::path file = kWork / "typed.h5";
  core::SnapshotMeta meta;
  meta.units = A;
  meta.code_version = "test";
  core::write_snapshot(file.string(), src, meta);

  State s;  // the run: its modules declared the same fields before the initial conditions
  s.units = B;
  s.particles.declare(tracer);
  s.particles.of(ParticleType::Sink).declare(spin);
  CapturingLog log;
  s.log = &log;
  RunContext ctx;
  ctx.units = B;
  plugins::SnapshotIC ic(testing::resolve_params(plugins::SnapshotIC::describe(), {{"file", file.string()}}), ctx);
  ParticleBuilder b(s.particles);
  ic.generate(b, s);

  const Particles& p = s.particles;
  const double L = A.length_cm / B.length_cm, V = A.velocity_cm_s / B.velocity_cm_s;
  REQUIRE(p.size() == 5);
  REQUIRE(p.sinks().size() == 2);
  CHECK(p.id == src.id);
  CHECK(p.sinks().id == src.sinks().id);
  for (std::size_t i = 0; i < 5; ++i) {
    CHECK(p.x[i] == Approx(src.x[i] * L).epsilon(1e-14));
    CHECK(p.vy[i] == Approx(src.vy[i] * V).epsilon(1e-14));
    CHECK(p.m[i] == Approx(src.m[i] * A.mass_g / B.mass_g).epsilon(1e-14));
    CHECK(p.u[i] == Approx(src.u[i] * A.specific_energy_erg_g / B.specific_energy_erg_g).epsilon(1e-14));
    CHECK(p.h[i] == Approx(src.h[i] * L).epsilon(1e-14));
    CHECK(p.rho[i] == Approx(src.rho[i] * A.density_g_cm3 / B.density_g_cm3).epsilon(1e-14));
    CHECK(p.field("Tracer")[i] == src.field("Tracer")[i]);  // K in both runs
  }
  for (std::size_t k = 0; k < 6; ++k) CHECK(p.sinks().field("Spin")[k] == Approx(src.sinks().field("Spin")[k] * V).epsilon(1e-14));
  for (std::size_t i = 0; i < 2; ++i) CHECK(p.sinks().h[i] == Approx(src.sinks().h[i] * L).epsilon(1e-14));
  CHECK(p.domain.periodic[0]);
  CHECK_FALSE(p.domain.periodic[1]);
  CHECK(p.domain.lo[0] == Approx(-L).epsilon(1e-14));
  CHECK(p.domain.hi[0] == Approx(L).epsilon(1e-14));
  CHECK(log.says("registered fields read: PartType0/Tracer, PartType3/Spin"));
  CHECK(log.says("the run's periodic domain from the file"));
}

TEST_CASE("IDs: a section after the snapshot numbers above it, overlapping IDs are an error", "[ic_snapshot]") {
  const std::string snapshot = "{plugin: snapshot, file: " + source_snapshot().string() + "}";
  const std::string lattice = "{plugin: lattice, particles: 27, box_min: [5, 5, 5], box_max: [6, 6, 6]}";
  auto initialise = [&](const std::string& name, const std::string& sections, State& s) {
    const fs::path file = kWork / (name + ".yaml");
    std::ofstream(file) << "units: {mass: 1.0e4 Msun, length: 12.6 pc}\ngravity: {plugin: direct}\n"
                        << "initial_conditions: [" << sections << "]\n";
    core::RunOptions o;
    o.config_file = file.string();
    core::PreparedRun run = core::prepare_run(o);
    core::RunLog log;
    core::ModuleSet modules = core::create_modules(run, log);
    core::initialise_state(modules, s, run.units, log);
  };
  State s;
  initialise("after", snapshot + ", " + lattice, s);
  std::vector<std::int64_t> ids = s.particles.id;
  REQUIRE(ids.size() == 327);
  const std::int64_t file_max = *std::max_element(ids.begin(), ids.begin() + 300);
  for (std::size_t i = 300; i < ids.size(); ++i) CHECK(ids[i] > file_max);
  std::sort(ids.begin(), ids.end());
  CHECK(std::adjacent_find(ids.begin(), ids.end()) == ids.end());

  State t;
  try {
    initialise("before", lattice + ", " + snapshot, t);
    FAIL("overlapping IDs were accepted");
  } catch (const ConfigError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("before.yaml:3:") && Catch::Contains("initial_conditions.1.file:") &&
                                          Catch::Contains("is used twice") && Catch::Contains("ids: renumber"));
  }
}

TEST_CASE("sinks: the sink plugin's fields come back into the sink set, and fields the run lacks are named",
          "[ic_snapshot]") {
  const UnitSystem A = UnitSystem::from_mass_length(1e4 * constants::M_sun, 12.6 * constants::parsec);
  const UnitSystem B = UnitSystem::from_mass_length(3e3 * constants::M_sun, 2.0 * constants::parsec);
  const FieldInfo sink_fields[] = {
      {"AccretionRadius", 1, "code_length", "accretion radius", true},
      {"FormationTime", 1, "code_time", "time the sink formed", true},
      {kSpinField, 3, "code_mass*code_length*code_velocity", "intrinsic angular momentum", true},
      {"AccretedMass", 1, "code_mass", "mass accreted so far", true},
      {"AccretionRate", 1, "code_mass/code_time", "accretion rate", true}};
  Particles src;
  for (const FieldInfo& f : sink_fields) src.sinks().declare(f);
  {
    ParticleBuilder b(src);
    for (int i = 0; i < 4; ++i) b.add(Vec3(0.1 * i, 0, 0), Vec3::Zero(), 0.2, 10.0, 1.0);
    for (int i = 0; i < 2; ++i) {
      const std::size_t k = b.add_particle(ParticleType::Sink, Vec3(0, 0.5 * i, 0), Vec3(0.1, 0, 0), 0.1, 0.02);
      for (const FieldInfo& f : sink_fields)
        for (int c = 0; c < f.components; ++c) src.sinks().field(f.name)[f.components * k + c] = 0.5 + i + 0.25 * c;
    }
  }
  fs::create_directories(kWork);
  const std::string file = (kWork / "sinks.h5").string();
  core::SnapshotMeta meta;
  meta.units = A;
  meta.code_version = "test";
  core::write_snapshot(file, src, meta);

  // The run's sink module declares the same fields: each one back, converted by its own unit.
  Loaded same;
  for (const FieldInfo& f : sink_fields) same.state.particles.sinks().declare(f);
  load(same, {{"file", file}}, B);
  const ParticleSet& s = same.state.particles.sinks();
  REQUIRE(s.size() == 2);
  CHECK(s.id == src.sinks().id);
  const double L = A.length_cm / B.length_cm, M = A.mass_g / B.mass_g, T = A.time_s / B.time_s;
  const double V = A.velocity_cm_s / B.velocity_cm_s;
  const std::pair<const char*, double> factor[] = {
      {"AccretionRadius", L}, {"FormationTime", T}, {"Spin", M * L * V}, {"AccretedMass", M}, {"AccretionRate", M / T}};
  for (const auto& [name, to_b] : factor) {
    INFO(name);
    const std::size_t n = s.size() * static_cast<std::size_t>(s.extra_fields()[static_cast<std::size_t>(s.find_field(name).index)].components);
    for (std::size_t k = 0; k < n; ++k) CHECK(s.field(name)[k] == Approx(src.sinks().field(name)[k] * to_b).epsilon(1e-13));
  }
  CHECK(same.log.says("registered fields read: PartType3/AccretionRadius, PartType3/FormationTime, PartType3/Spin, "
                      "PartType3/AccretedMass, PartType3/AccretionRate"));
  CHECK_FALSE(same.log.says("fields no module of this run declares"));

  // A run without the sink module: the sinks come in as massive particles, their fields are named
  // in a warning; a field the run declares that the file lacks is named too (left at 0).
  Loaded other;
  other.state.particles.sinks().declare({"AccretionRadius", 1, "code_length", "accretion radius", true});
  other.state.particles.sinks().declare({"Luminosity", 1, "erg/s", "a field the file does not have", true});
  load(other, {{"file", file}}, B);
  const ParticleSet& o = other.state.particles.sinks();
  REQUIRE(o.size() == 2);
  CHECK(o.m[1] == Approx(0.1 * M).epsilon(1e-14));
  CHECK(o.field("AccretionRadius")[1] == Approx(1.5 * L).epsilon(1e-13));
  CHECK(o.field("Luminosity")[1] == 0.0);
  CHECK_FALSE(o.has_field("AccretedMass"));
  CHECK(other.log.says("warning: snapshot: '" + file +
                       "': fields no module of this run declares, not carried over: PartType3/AccretedMass, "
                       "PartType3/AccretionRate, PartType3/FormationTime, PartType3/Spin"));
  CHECK(other.log.says("fields this run's modules declare that the file does not hold, left at 0: PartType3/Luminosity"));
}
