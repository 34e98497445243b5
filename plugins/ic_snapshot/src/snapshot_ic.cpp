#include "snapshot_ic.hpp"

#include <filesystem>
#include <sstream>

#include "snapshot_loader.hpp"

namespace cloudfall::plugins {

using namespace snapshot_ic;

namespace {

std::string type_names() {
  std::string s;
  for (ParticleType t : all_particle_types)
    s += std::string(s.empty() ? "" : ", ") + particle_type_name(t) + " (" + std::to_string(static_cast<int>(t)) + ")";
  return s;
}

void read_types(const Params& p, Request& r) {
  const auto words = p.get<std::vector<std::string>>("types");
  if (words.empty()) p.error("types", "give `all` or at least one particle type: " + type_names());
  r.all_types = false;
  for (const std::string& word : words) {
    if (word == "all") {
      r.all_types = true;
      continue;
    }
    bool known = false;
    for (ParticleType t : all_particle_types)
      if (word == particle_type_name(t) || word == std::to_string(static_cast<int>(t)))
        r.types[static_cast<std::size_t>(t)] = known = true;
    if (!known) p.error("types", "unknown particle type '" + word + "'; give `all` or names or numbers of: " + type_names());
  }
  if (r.all_types && words.size() > 1) p.error("types", "`all` already means every type: give it alone");
}

void read_unit_override(const Params& p, Request& r) {
  const char* keys[3] = {"length_unit", "mass_unit", "velocity_unit"};
  int given = 0;
  for (const char* k : keys) given += p.has(k) ? 1 : 0;
  if (given == 0) return;
  for (const char* k : keys)
    if (!p.has(k)) p.error(k, "give length_unit, mass_unit and velocity_unit together (they replace the file's units)");
  r.units = units_from(p.get<double>("length_unit"), p.get<double>("mass_unit"), p.get<double>("velocity_unit"), "the run file");
}

std::string quantity_note(const TypePlan& gas, const Plan& plan) {
  std::ostringstream s;
  s << "gas from " << (gas.energy.empty() ? gas.temperature : gas.energy);
  s << (gas.smoothing.empty() ? "; no smoothing length (the hydro module's first guess)" : "; " + plan.smoothing.note);
  if (gas.density.empty()) s << "; no density";
  return s.str();
}

// A problem of the file, located at the key that chose what failed (`types`, `thermal`, ...) when
// the run file gives it, else at `file` (the key that names the file, always given).
[[noreturn]] void fail(const Params& p, const FileProblem& e) {
  p.error(p.given(e.key) ? e.key : "file", e.what());
}

}  // namespace

ParamSpec SnapshotIC::describe() {
  ParamSpec s("snapshot",
              "particles of an HDF5 snapshot (cloudfall's own, GADGET-4's or SWIFT's) in the run's code units: "
              "positions, velocities, masses, IDs, u or T, h (as Monaghan's h, support 2h), density");
  s.required<std::string>("file", "the HDF5 snapshot; a relative path is taken from the run file's folder");
  s.choice("format", SnapshotFormat::Auto,
           {{"auto", SnapshotFormat::Auto},
            {"cloudfall", SnapshotFormat::Cloudfall},
            {"gadget4", SnapshotFormat::Gadget4},
            {"swift", SnapshotFormat::Swift}},
           "layout: auto tells cloudfall's (/Header CodeVersion), SWIFT's (/Header Code, /Units U_L) and "
           "GADGET's (any other /Header NumPart_Total) apart");
  s.optional<std::vector<std::string>>(
      "types", std::vector<std::string>{"all"},
      "particle types to read: all (every type the file has), or names or numbers: gas 0, dark_matter 1, "
      "dark_matter_background 2, sinks 3, stars 4, black_holes 5");
  s.choice("thermal", Thermal::Auto,
           {{"auto", Thermal::Auto}, {"internal_energy", Thermal::InternalEnergy}, {"temperature", Thermal::Temperature}},
           "the gas starts from: auto = internal energy when the file has it, else temperature (the EOS then sets "
           "u); internal_energy or temperature insist on one");
  s.choice("ids", IdPolicy::File, {{"file", IdPolicy::File}, {"renumber", IdPolicy::Renumber}},
           "file: keep ParticleIDs (unique over every type and section, else an error); renumber: number the "
           "particles as other initial conditions do");
  s.choice("domain", DomainPolicy::Auto,
           {{"auto", DomainPolicy::Auto}, {"file", DomainPolicy::File}, {"open", DomainPolicy::Open}},
           "the run's domain: auto = a cloudfall file's periodic domain, else left as it is; file = also a "
           "GADGET or SWIFT file's BoxSize as a periodic box [0, BoxSize) on every axis; open = never");
  s.optional_unset<double>("kernel_gamma",
                           "SWIFT files: support H/h of the kernel that wrote them (cloudfall's h = gamma h_SWIFT "
                           "/ 2); default from /HydroScheme 'Kernel function', else the cubic spline's 1.825742")
      .min_exclusive(0.0);
  s.optional_unset<double>("length_unit", "the file's length unit, replacing the one it records (give all three)")
      .unit("cm")
      .min_exclusive(0.0);
  s.optional_unset<double>("mass_unit", "the file's mass unit, replacing the one it records (give all three)")
      .unit("g")
      .min_exclusive(0.0);
  s.optional_unset<double>("velocity_unit", "the file's velocity unit, replacing the one it records (give all three)")
      .unit("cm/s")
      .min_exclusive(0.0);
  return s;
}

SnapshotIC::SnapshotIC(const Params& p, const RunContext& context) : params_(p) {
  namespace fs = std::filesystem;
  const fs::path file = p.get<std::string>("file");
  const fs::path resolved = file.is_relative() && !context.config_dir.empty() ? fs::path(context.config_dir) / file : file;
  std::error_code ec;
  const fs::path absolute = fs::absolute(resolved, ec);
  path_ = (ec ? resolved : absolute).lexically_normal().string();
  request_.format = p.get<SnapshotFormat>("format");
  read_types(p, request_);
  request_.thermal = p.get<Thermal>("thermal");
  request_.ids = p.get<IdPolicy>("ids");
  request_.domain = p.get<DomainPolicy>("domain");
  if (p.has("kernel_gamma")) request_.kernel_gamma = p.get<double>("kernel_gamma");
  read_unit_override(p, request_);
  try {
    Hdf5Reader f(path_);
    plan_ = make_plan(f, request_);
  } catch (const FileProblem& e) {
    fail(p, e);
  }
}

std::size_t SnapshotIC::particle_count() const {
  std::size_t n = 0;
  for (const snapshot_ic::TypePlan& t : plan_.types) n += t.count;
  return n;
}

void SnapshotIC::generate(ParticleBuilder& builder, const State& state) {
  LoadReport report;
  try {
    Hdf5Reader f(path_);
    report = load_particles(f, plan_, request_.ids, state.units, builder);
  } catch (const FileProblem& e) {
    fail(params_, e);
  }
  if (!state.log) return;
  std::ostringstream msg;
  msg << "snapshot: '" << path_ << "' (" << format_name(plan_.format) << ", units from " << plan_.units.source
      << ": L = " << plan_.units.length_cm << " cm, M = " << plan_.units.mass_g << " g, v = " << plan_.units.velocity_cm_s
      << " cm/s):";
  for (const TypePlan& t : plan_.types) msg << " " << particle_type_name(t.type) << " " << t.count;
  if (!plan_.types.empty() && plan_.types.front().type == ParticleType::Gas) msg << "; " << quantity_note(plan_.types.front(), plan_);
  msg << "; " << (request_.ids == IdPolicy::File ? "IDs from the file" : "IDs renumbered");
  if (plan_.domain) msg << "; the run's periodic domain from the file";
  msg << "; the file's time " << plan_.time << " is not carried over (the run starts at t = 0)";
  state.log->info(msg.str());
  for (const std::string& note : plan_.notes) state.log->info("snapshot: " + note);
  const auto list = [](const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
  };
  if (!report.fields.empty()) state.log->info("snapshot: registered fields read: " + list(report.fields));
  // The file's own per-particle fields dropped: worth a warning (a run from a sink snapshot without
  // the module that declares the sinks' fields keeps the sinks as plain massive particles).
  if (!report.unread.empty())
    state.log->warn("snapshot: '" + path_ + "': fields no module of this run declares, not carried over: " +
                    list(report.unread));
  if (!report.absent.empty())
    state.log->info("snapshot: fields this run's modules declare that the file does not hold, left at 0: " +
                    list(report.absent));
}

}  // namespace cloudfall::plugins
