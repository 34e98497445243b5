// Particle types (issue 9 item 2): sinks beside the gas, with their own fields and counts, in
// snapshots as /PartType3, moved by the integrator and attracting and attracted by every gravity
// module, with momentum conserved over all types.
#include <catch2/catch.hpp>

#include <cloudfall/massive_particles.hpp>
#include <cloudfall/testing.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cloudfall_core/simulation.hpp"
#include "cloudfall_core/snapshot.hpp"

using namespace cloudfall;
using namespace cloudfall::core;
namespace fs = std::filesystem;

namespace {

const std::string kFixtures = std::string(CLOUDFALL_BINARY_DIR) + "/tests/fixtures";

fs::path run_with(const std::string& name, const std::string& gravity) {
  const fs::path dir = fs::path(CLOUDFALL_BINARY_DIR) / "tests" / "particle_types";
  fs::create_directories(dir);
  const fs::path out = dir / name;
  fs::remove_all(out);
  const fs::path file = dir / (name + ".yaml");
  std::ofstream(file) << "plugin_path: " << kFixtures << "\n"
                      << "initial_conditions: {plugin: gas_and_sink, particles: 300}\n"
                      << "gravity: " << gravity << "\n"
                      << "run: {end_time: 0.2, dt_max: 0.01}\n"
                      << "output: {dir: " << out.string() << ", snapshot_interval: 0.1}\n";
  RunOptions o;
  o.config_file = file.string();
  o.quiet = true;
  REQUIRE(run_simulation(o) == 0);
  return out;
}

}  // namespace

TEST_CASE("particle types: each type has its own count, fields and handles", "[particles]") {
  Particles p;
  p.resize(5);
  ParticleSet& sinks = p.sinks();
  CHECK(sinks.type() == ParticleType::Sink);
  const FieldHandle spin = sinks.declare({"Spin", 3, "code_length*code_velocity", "sink spin", true});
  sinks.resize(2);
  CHECK(p.size() == 5);
  CHECK(p.total_size() == 7);
  sinks.data(spin)[5] = 2.5;
  CHECK(sinks.field("Spin")[5] == 2.5);
  CHECK_FALSE(p.has_field("Spin"));  // a sink field is not a gas field
  CHECK_THROWS_WITH(p.data(spin), Catch::Contains("not declared for gas"));
  CHECK(p.massive_sets().size() == 2);
  CHECK(std::string(particle_type_name(ParticleType::Star)) == "stars");
}

TEST_CASE("particle types: the builder gives unique IDs across types", "[particles]") {
  Particles p;
  ParticleBuilder b(p);
  b.add(Vec3(0, 0, 0), Vec3::Zero(), 1.0, 10.0);
  b.add_particle(ParticleType::Sink, Vec3(1, 0, 0), Vec3::Zero(), 0.5, 0.1);
  b.add(Vec3(0, 1, 0), Vec3::Zero(), 1.0, 10.0);
  CHECK(p.id == std::vector<std::int64_t>{0, 2});
  CHECK(p.sinks().id == std::vector<std::int64_t>{1});
  CHECK(p.next_id() == 3);
  CHECK_THROWS_WITH(b.add_particle(ParticleType::Gas, Vec3::Zero(), Vec3::Zero(), 1, 1), Catch::Contains("add()"));
}

TEST_CASE("particle types: MassiveParticles is the gas itself in a gas-only run and a gathered list otherwise",
          "[particles]") {
  Particles p;
  p.resize(3);
  p.m = {1, 2, 3};
  MassiveParticles all;
  all.gather(p);
  CHECK_FALSE(all.gathered());
  CHECK(all.m == p.m.data());
  p.sinks().resize(1);
  p.sinks().m[0] = 7;
  all.gather(p);
  REQUIRE(all.gathered());
  CHECK(all.n == 4);
  CHECK(all.m[3] == 7);
  CHECK(all.type_of(3) == ParticleType::Sink);
  CHECK(all.type_of(1) == ParticleType::Gas);
  all.ax[3] = 1.5;
  all.phi[3] = -2;
  p.sinks().ax[0] = 0.5;
  all.scatter(p);
  CHECK(p.sinks().ax[0] == 2.0);  // added
  CHECK(p.sinks().phi[0] == -2);  // written
}

TEST_CASE("particle types: a sink is written as /PartType3 and read back; gas-only files are unchanged",
          "[particles][snapshot]") {
  const fs::path dir = fs::path(CLOUDFALL_BINARY_DIR) / "tests" / "particle_types";
  fs::create_directories(dir);
  Particles p;
  p.resize(4);
  for (std::size_t i = 0; i < 4; ++i) p.id[i] = static_cast<std::int64_t>(i), p.m[i] = 0.25, p.x[i] = 0.1 * i;
  ParticleSet& s = p.sinks();
  s.declare({"AccretedMass", 1, "code_mass", "mass accreted so far", true});
  s.resize(1);
  s.id[0] = 4, s.m[0] = 2.0, s.x[0] = 0.5, s.vy[0] = -0.25, s.h[0] = 0.01, s.field("AccretedMass")[0] = 0.125;
  SnapshotMeta meta;
  meta.units = testing::cloud_units();
  meta.code_version = "test";
  const std::string path = (dir / "with_sink.h5").string();
  write_snapshot(path, p, meta);
  const auto header = read_snapshot_attributes(path, "/Header");
  CHECK(header.at("NumPart_Total").values == std::vector<double>{4, 0, 0, 1, 0, 0});
  Particles q;
  read_snapshot(path, q);
  REQUIRE(q.sinks().size() == 1);
  CHECK(q.sinks().id[0] == 4);
  CHECK(q.sinks().m[0] == 2.0);
  CHECK(q.sinks().vy[0] == -0.25);
  CHECK(q.sinks().h[0] == 0.01);
  CHECK(q.sinks().field("AccretedMass")[0] == 0.125);
  CHECK(read_snapshot_attributes(path, "/PartType3/Softening").at("units").text == "code_length");
  CHECK(q.size() == 4);
}

TEST_CASE("particle types: direct gravity moves a sink through the gas and conserves momentum over all types",
          "[particles][validation]") {
  const fs::path out = run_with("direct", "{plugin: direct, softening: 0.05}");
  const auto stats = testing::read_stats_csv((out / "stats.csv").string());
  // Pairwise forces of every type on every type: the total momentum (the sink starts with all of
  // it, 0.1 x (0, 0.5, 0.1)) stays constant to round-off over the run.
  for (const char* c : {"px", "py", "pz"})
    for (double v : stats.at(c)) CHECK(std::abs(v - stats.at(c).front()) < 1e-13);
  CHECK(stats.at("py").front() == Approx(0.05).epsilon(1e-12));
  Particles start, end;
  read_snapshot((out / "snapshot_0000.h5").string(), start);
  read_snapshot((out / "snapshot_0002.h5").string(), end);
  REQUIRE(end.sinks().size() == 1);
  CHECK(end.sinks().y[0] > start.sinks().y[0] + 0.05);  // it moved (v_y = 0.5 over t = 0.2)
  CHECK(start.sinks().ax[0] < 0);                       // pulled towards the gas ball's centre
  CHECK(end.sinks().phi[0] < 0);
}

TEST_CASE("particle types: multigrid gravity acts on the sink too", "[particles][validation]") {
  const fs::path out = run_with("multigrid", "{plugin: multigrid}");
  const auto stats = testing::read_stats_csv((out / "stats.csv").string());
  // The grid's forces are pairwise-symmetric only to the solver's tolerance (ML91 sec. 6): the
  // momentum drifts by much less than 1e-3 of sum m|v| (the README's bound for multigrid runs).
  const double p0 = stats.at("py").front();
  for (double v : stats.at("py")) CHECK(std::abs(v - p0) < 1e-3 * 0.05 + 1e-4);
  Particles end;
  read_snapshot((out / "snapshot_0002.h5").string(), end);
  REQUIRE(end.sinks().size() == 1);
  CHECK(end.sinks().phi[0] < 0);
  CHECK(std::abs(end.sinks().ax[0]) > 0);
}
