// The output side of sink particles (issue 13 item 3): the Spin convention in the angular-momentum
// totals (particles.hpp kSpinField), sinks.csv (core/src/run/sink_table.*: its columns, the stats
// row's instant, cut back and continued on resume like stats.csv), and runs with sinks, with none
// yet, and with none possible. The runs use the fixture initial conditions `gas_and_sink`, whose
// `sink_fields: true` declares the fields the sink plugin declares.
#include <catch2/catch.hpp>

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cloudfall/errors.hpp"
#include "cloudfall_core/run_log.hpp"
#include "cloudfall_core/simulation.hpp"
#include "cloudfall_core/snapshot.hpp"
#include "cloudfall_core/state_control.hpp"
#include "sink_fields.hpp"
#include "sink_table.hpp"
#include "time_bins.hpp"

using namespace cloudfall;
using namespace cloudfall::core;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const fs::path kWork = fs::path(CLOUDFALL_BINARY_DIR) / "tests" / "sink_output";
const std::string kFixtures = std::string(CLOUDFALL_BINARY_DIR) + "/tests/fixtures";

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream is(text);
  while (std::getline(is, item, sep)) out.push_back(item);
  return out;
}

// A CSV file: its header's names and its rows' fields.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == name) return k;
    FAIL("no column " << name);
    return 0;
  }
  double value(std::size_t row, const std::string& name) const { return std::strtod(rows[row][column(name)].c_str(), nullptr); }
};

CsvTable read_table(const fs::path& f) {
  CsvTable t;
  const std::vector<std::string> lines = split(slurp(f), '\n');
  REQUIRE_FALSE(lines.empty());
  t.columns = split(lines[0], ',');
  for (std::size_t k = 1; k < lines.size(); ++k) {
    t.rows.push_back(split(lines[k], ','));
    REQUIRE(t.rows.back().size() == t.columns.size());
  }
  return t;
}

// A run of the gas_and_sink fixture with direct gravity into kWork/name (`extra`: more YAML).
// Returns its exit status.
int run_fixture(const std::string& name, const std::string& ic, const std::string& extra = "",
                const std::vector<Override>& overrides = {}) {
  fs::create_directories(kWork);
  const fs::path out = kWork / name;
  fs::remove_all(out);
  const fs::path file = kWork / (name + ".yaml");
  std::ofstream(file) << "plugin_path: " << kFixtures << "\n"
                      << "initial_conditions: {plugin: gas_and_sink, particles: 200, " << ic << "}\n"
                      << "gravity: {plugin: direct, softening: 0.05}\n"
                      << "run: {end_time: 0.1, dt_max: 0.01}\n"
                      << "output: {dir: " << out.string()
                      << ", snapshot_interval: 0.05, log_interval_steps: 3, checkpoint_every: 0}\n"
                      << extra;
  RunOptions o;
  o.config_file = file.string();
  o.overrides = overrides;
  o.quiet = true;
  return run_simulation(o);
}

Override set(const std::string& key, const std::string& value) {
  Override o;
  o.key = key;
  o.value = value;
  return o;
}

int resume(const fs::path& dir, const std::vector<Override>& overrides) {
  RunOptions o;
  o.overrides = overrides;
  o.quiet = true;
  return resume_simulation(dir.string(), o);
}

fs::path newest_checkpoint(const fs::path& dir) {
  fs::path newest;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string f = e.path().filename().string();
    if (f.rfind("checkpoint_", 0) == 0 && e.path().extension() == ".h5" && (newest.empty() || e.path() > newest))
      newest = e.path();
  }
  REQUIRE_FALSE(newest.empty());
  return newest;
}

// Removes the record `key` from /Checkpoint/Core: a checkpoint as an older cloudfall wrote it.
void remove_core_record(const fs::path& checkpoint, const std::string& key) {
  const hid_t f = H5Fopen(checkpoint.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t g = H5Gopen2(f, "/Checkpoint/Core", H5P_DEFAULT);
  REQUIRE(g >= 0);
  struct Search {
    std::string key, found;
  } search{key, {}};
  hsize_t idx = 0;
  H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, &idx,
             [](hid_t group, const char* name, const H5L_info_t*, void* data) -> herr_t {
               auto& s = *static_cast<Search*>(data);
               const hid_t a = H5Aopen_by_name(group, name, "key", H5P_DEFAULT, H5P_DEFAULT);
               const hid_t type = H5Aget_type(a);
               char* text = nullptr;
               H5Aread(a, type, &text);
               if (text && s.key == text) s.found = name;
               H5free_memory(text);
               H5Tclose(type);
               H5Aclose(a);
               return s.found.empty() ? 0 : 1;
             },
             &search);
  REQUIRE_FALSE(search.found.empty());
  REQUIRE(H5Ldelete(g, search.found.c_str(), H5P_DEFAULT) >= 0);
  H5Gclose(g);
  REQUIRE(H5Fclose(f) >= 0);
}

}  // namespace

TEST_CASE("sink output: a Spin field of a non-gas type adds to the angular-momentum totals", "[sinks]") {
  State s;
  Particles& p = s.particles;
  p.declare({kSpinField, 3, "code_mass*code_length*code_velocity", "gas: not the convention", true});
  p.resize(1);
  p.m[0] = 2, p.x[0] = 1, p.vy[0] = 3;  // l_z = 6
  p.field(kSpinField)[2] = 1000;          // not counted: the convention is for non-gas types
  ParticleSet& q = p.sinks();
  q.declare({kSpinField, 3, "code_mass*code_length*code_velocity", "intrinsic angular momentum", true});
  q.resize(2);
  q.m = {0.5, 0.25};
  q.y[1] = 2, q.vz[1] = 4;  // l_x = 0.25 * 2 * 4 = 2
  const double spin[6] = {0.1, 0.2, 0.3, 1, 2, 3};
  std::copy(spin, spin + 6, q.field(kSpinField));
  ParticleSet& stars = p.of(ParticleType::Star);
  stars.declare({kSpinField, 1, "1", "a scalar under the name: not counted", true});
  stars.resize(1);
  stars.m[0] = 1, stars.field(kSpinField)[0] = 100;

  const Totals t = compute_totals(s, {});
  CHECK(t.l[0] == Approx(2 + 1.1));
  CHECK(t.l[1] == Approx(2.2));
  CHECK(t.l[2] == Approx(6 + 3.3));

  // The orbital part takes the view's positions and velocities, the spin is added as it is.
  const double x[2] = {0, 0}, y[2] = {0, 0}, z[2] = {0, 0};
  DiagnosticView v;
  v.other[static_cast<int>(ParticleType::Sink)].x = x, v.other[static_cast<int>(ParticleType::Sink)].y = y;
  v.other[static_cast<int>(ParticleType::Sink)].z = z;
  const Totals at_origin = compute_totals(s, v);
  CHECK(at_origin.l[0] == Approx(1.1));
  CHECK(at_origin.l[2] == Approx(6 + 3.3));
}

TEST_CASE("sink output: sinks.csv is written when a run has sinks or a module declared fields on them",
          "[sinks]") {
  Particles p;
  CHECK_FALSE(SinkTable::wanted(p.sinks()));
  declare_time_step_fields(p);  // the core's own individual-step fields are not a sign of sinks
  CHECK_FALSE(SinkTable::wanted(p.sinks()));
  Particles with_field;
  with_field.sinks().declare({"AccretionRadius", 1, "code_length", "r_acc", true});
  CHECK(SinkTable::wanted(with_field.sinks()));
  Particles with_sink;
  with_sink.sinks().resize(1);
  CHECK(SinkTable::wanted(with_sink.sinks()));
}

TEST_CASE("sink output: sinks.csv has one line per sink per row, at the view's instant, and continues on resume",
          "[sinks]") {
  fs::create_directories(kWork);
  const fs::path path = kWork / "table.csv";
  fs::remove(path);
  State s;
  ParticleSet& q = s.particles.sinks();
  q.declare({"AccretionRadius", 1, "code_length", "r_acc", true});
  q.declare({kSpinField, 3, "code_mass*code_length*code_velocity", "spin", true});
  q.declare({"Work", 1, "1", "scratch, not an output field", false});
  declare_time_step_fields(s.particles);
  q.resize(2);
  q.id = {7, 9000000000LL};
  q.m = {0.1, 0.3};
  q.x = {1, 2}, q.y = {3, 4}, q.z = {5, 6};
  q.vx = {-1, -2}, q.vy = {-3, -4}, q.vz = {-5, -6};
  q.field("AccretionRadius")[0] = 0.1, q.field("AccretionRadius")[1] = 1.0 / 3.0;
  for (int k = 0; k < 6; ++k) q.field(kSpinField)[k] = 0.5 * k;
  StateControl::set_step(s, 12);
  StateControl::set_time(s, 0.1);

  SinkTable table;
  table.write(s, {});  // not open: nothing, no file
  CHECK_FALSE(fs::exists(path));
  table.open(path.string(), q);
  const double mid_x[2] = {1.5, 2.5}, mid_vz[2] = {-5.5, -6.5};
  DiagnosticView v;  // an integrator that keeps x and vz of the instant (y, z, vx, vy: the arrays)
  v.other[static_cast<int>(ParticleType::Sink)].x = mid_x;
  v.other[static_cast<int>(ParticleType::Sink)].vz = mid_vz;
  table.write(s, v);
  const std::uint64_t after_first = table.bytes();

  CsvTable t = read_table(path);
  CHECK(t.columns == std::vector<std::string>{"step", "time", "id", "mass", "x", "y", "z", "vx", "vy", "vz",
                                              "AccretionRadius", "Spin_x", "Spin_y", "Spin_z"});
  REQUIRE(t.rows.size() == 2);
  CHECK(t.rows[0][0] == "12");
  CHECK(t.rows[1][2] == "9000000000");
  CHECK(t.rows[0][1] == "0.1");  // the shortest form that reads back exactly
  CHECK(t.value(1, "AccretionRadius") == 1.0 / 3.0);
  CHECK(t.value(1, "mass") == 0.3);
  CHECK(t.value(0, "x") == 1.5);
  CHECK(t.value(1, "x") == 2.5);
  CHECK(t.value(1, "y") == 4);
  CHECK(t.value(1, "vz") == -6.5);
  CHECK(t.value(1, "Spin_z") == 2.5);

  // No sinks (yet, or all gone): no line.
  State empty;
  empty.particles.sinks().declare({"AccretionRadius", 1, "code_length", "r_acc", true});
  table.write(empty, {});
  CHECK(table.bytes() == after_first);

  // A second row, then a resume from a checkpoint taken after the first: cut back, continued.
  StateControl::set_step(s, 13);
  table.write(s, {});
  table.flush();
  CHECK(read_table(path).rows.size() == 4);
  SinkTable resumed;
  resumed.reopen(path.string(), q, after_first);
  CHECK(resumed.bytes() == after_first);
  CHECK(read_table(path).rows.size() == 2);
  StateControl::set_step(s, 14);
  resumed.write(s, {});
  resumed.flush();
  t = read_table(path);
  REQUIRE(t.rows.size() == 4);
  CHECK(t.rows[2][0] == "14");
  CHECK(t.value(2, "x") == 1);  // the arrays themselves without a view

  // Other columns than the file's: the file is not the checkpoint run's.
  ParticleSet other(ParticleType::Sink);
  other.declare({"AccretionRadius", 1, "code_length", "r_acc", true});
  SinkTable wrong;
  CHECK_THROWS_WITH(wrong.reopen(path.string(), other, after_first), Contains("does not start with the columns"));
}

TEST_CASE("sink output: a run with sinks writes sinks.csv at every stats row, and /PartType3 with the sink fields",
          "[sinks][run]") {
  REQUIRE(run_fixture("with_sinks", "sinks: 2, sink_fields: true") == 0);
  const fs::path dir = kWork / "with_sinks";
  const CsvTable stats = read_table(dir / "stats.csv");
  const CsvTable sinks = read_table(dir / "sinks.csv");
  CHECK(sinks.columns == std::vector<std::string>{"step", "time", "id", "mass", "x", "y", "z", "vx", "vy", "vz",
                                                  "AccretionRadius", "FormationTime", "Spin_x", "Spin_y", "Spin_z",
                                                  "AccretedMass", "AccretionRate"});  // not Scratch (no output)
  REQUIRE(stats.rows.size() >= 4);
  REQUIRE(sinks.rows.size() == 2 * stats.rows.size());
  for (std::size_t r = 0; r < stats.rows.size(); ++r) {
    for (std::size_t k = 0; k < 2; ++k) {
      const std::size_t row = 2 * r + k;
      INFO("stats row " << r << ", sink " << k);
      CHECK(sinks.rows[row][0] == stats.rows[r][0]);
      CHECK(sinks.value(row, "time") == Approx(stats.value(r, "time")).epsilon(1e-11));
      CHECK(sinks.rows[row][2] == std::to_string(200 + k));  // the gas has IDs 0 ... 199
      CHECK(sinks.value(row, "mass") == 0.1);
      CHECK(sinks.value(row, "AccretionRadius") == 0.01 * (k + 1));
      CHECK(sinks.value(row, "Spin_y") == 2e-3 * (k + 1));
    }
  }
  CHECK(sinks.value(0, "x") == 0.3);          // the initial row: the initial positions
  CHECK(sinks.value(0, "y") == 0.0);
  CHECK(sinks.value(1, "y") == Approx(0.1));  // the second sink, 0.1 further along y
  CHECK(sinks.value(sinks.rows.size() - 1, "x") != 0.3);  // they moved

  const std::string snap = (dir / "snapshot_0002.h5").string();
  const auto header = read_snapshot_attributes(snap, "/Header");
  CHECK(header.at("NumPart_Total").values == std::vector<double>{200, 0, 0, 2, 0, 0});
  for (const FieldInfo& f : sink_test::sink_fields()) {  // the common datasets: test_snapshot
    INFO(f.name);
    const auto a = read_snapshot_attributes(snap, "/PartType3/" + f.name);
    CHECK(a.at("units").text == f.unit);
    CHECK(a.at("description").text == f.doc);
  }
  CHECK(read_snapshot_attributes(snap, "/PartType3/Coordinates").at("units").text == "code_length");
  CHECK_THROWS_WITH(read_snapshot_attributes(snap, "/PartType3/Scratch"), Contains("no object"));
}

TEST_CASE("sink output: sinks.csv after a stop and a resume is the file of the run left alone", "[sinks][run]") {
  REQUIRE(run_fixture("alone", "sinks: 2, sink_fields: true") == 0);
  // Stopped at step 4: the checkpoint is written before the end-of-run row (step 4 is no multiple of
  // log_interval_steps = 3), so the resume must cut that row off sinks.csv again.
  REQUIRE(run_fixture("stopped", "sinks: 2, sink_fields: true", "", {set("run.max_steps", "4")}) == 4);  // 4: stopped early
  const fs::path stopped = kWork / "stopped";
  CHECK(read_table(stopped / "sinks.csv").rows.back()[0] == "4");
  REQUIRE(resume(stopped, {set("run.max_steps", "1000")}) == 0);
  CHECK(slurp(stopped / "sinks.csv") == slurp(kWork / "alone" / "sinks.csv"));

  // A checkpoint without the sinks.csv length (written before sinks.csv existed) still resumes;
  // the file is then neither cut nor continued.
  REQUIRE(run_fixture("old_checkpoint", "sinks: 2, sink_fields: true", "", {set("run.max_steps", "4")}) == 4);
  const fs::path old = kWork / "old_checkpoint";
  remove_core_record(newest_checkpoint(old), "sinks_bytes");
  const std::string before = slurp(old / "sinks.csv");
  REQUIRE(resume(old, {set("run.max_steps", "1000")}) == 0);
  CHECK(slurp(old / "sinks.csv") == before);
  CHECK(read_table(old / "stats.csv").rows.size() == read_table(kWork / "alone" / "stats.csv").rows.size());
}

TEST_CASE("sink output: no sinks yet, and none possible", "[sinks][run]") {
  // Fields declared but no sink yet: the header alone, and snapshots without /PartType3.
  REQUIRE(run_fixture("none_yet", "sinks: 0, sink_fields: true") == 0);
  const fs::path dir = kWork / "none_yet";
  const CsvTable sinks = read_table(dir / "sinks.csv");
  CHECK(sinks.columns.size() == 17);
  CHECK(sinks.rows.empty());
  const std::string snap = (dir / "snapshot_0001.h5").string();
  CHECK(read_snapshot_attributes(snap, "/Header").at("NumPart_Total").values == std::vector<double>{200, 0, 0, 0, 0, 0});
  CHECK_THROWS_WITH(read_snapshot_attributes(snap, "/PartType3"), Contains("no object"));
  Particles back;
  read_snapshot(snap, back);
  CHECK(back.size() == 200);
  CHECK(back.sinks().empty());

  // Neither sinks nor sink fields: no sinks.csv, also with individual steps (whose TimeBin and
  // TimeStep the core declares on every type).
  REQUIRE(run_fixture("gas_only", "sinks: 0") == 0);
  CHECK_FALSE(fs::exists(kWork / "gas_only" / "sinks.csv"));
  REQUIRE(run_fixture("gas_only_individual", "sinks: 0", "", {set("run.timesteps", "individual")}) == 0);
  CHECK_FALSE(fs::exists(kWork / "gas_only_individual" / "sinks.csv"));
  CHECK(fs::exists(kWork / "gas_only_individual" / "timebins.csv"));

  // Sinks with individual steps: the core's TimeBin and TimeStep are no columns.
  REQUIRE(run_fixture("individual", "sinks: 2, sink_fields: true", "", {set("run.timesteps", "individual")}) == 0);
  const CsvTable individual = read_table(kWork / "individual" / "sinks.csv");
  CHECK(individual.columns == sinks.columns);
  CHECK(individual.rows.size() == 2 * read_table(kWork / "individual" / "stats.csv").rows.size());
}
