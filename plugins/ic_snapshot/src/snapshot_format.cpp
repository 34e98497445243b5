#include "snapshot_format.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <sstream>
#include <utility>

namespace cloudfall::snapshot_ic {

namespace {

constexpr const char* kGadgetUnits[3] = {"UnitLength_in_cm", "UnitMass_in_g", "UnitVelocity_in_cm_per_s"};
constexpr const char* kSwiftLength = "Unit length in cgs (U_L)";
constexpr const char* kSwiftMass = "Unit mass in cgs (U_M)";
constexpr const char* kSwiftTime = "Unit time in cgs (U_t)";
constexpr const char* kSwiftTemperature = "Unit temperature in cgs (U_T)";

// H/h of SWIFT's kernels in three dimensions, by the name SWIFT writes in /HydroScheme (its
// kernel_hydro.h, after Dehnen & Aly 2012, table 1).
const std::pair<const char*, double> kSwiftKernelGamma[] = {
    {"Cubic spline (M4)", 1.825742},   {"Quartic spline (M5)", 2.018932}, {"Quintic spline (M6)", 2.195775},
    {"Wendland C2", 1.936492},         {"Wendland C4", 2.207940},         {"Wendland C6", 2.449490},
};
constexpr double kSwiftDefaultGamma = 1.825742;  // SWIFT's default build: the cubic spline

std::string text_or_empty(const Hdf5Reader& f, const std::string& object, const std::string& name) {
  try {
    return f.has_attribute(object, name) ? f.text(object, name) : std::string();
  } catch (const FileProblem&) {
    return "";  // present but not a string: not the marker looked for
  }
}

bool has_all(const Hdf5Reader& f, const std::string& object, const char* const (&names)[3]) {
  for (const char* n : names)
    if (!f.has_attribute(object, n)) return false;
  return true;
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// The first attribute of those named that the file has, as one number.
std::optional<double> first_value(const Hdf5Reader& f, std::initializer_list<std::pair<const char*, const char*>> where) {
  for (const auto& [object, name] : where)
    if (f.has_attribute(object, name)) {
      const std::vector<double> v = f.reals(object, name);
      if (!v.empty()) return v[0];
    }
  return std::nullopt;
}

}  // namespace

const char* format_name(SnapshotFormat f) {
  switch (f) {
    case SnapshotFormat::Cloudfall: return "cloudfall";
    case SnapshotFormat::Gadget4: return "gadget4";
    case SnapshotFormat::Swift: return "swift";
    case SnapshotFormat::Auto: break;
  }
  return "auto";
}

SnapshotFormat detect_format(const Hdf5Reader& f) {
  if (f.has_attribute("/Header", "CodeVersion") && f.has_attribute("/Units", "length_cm")) return SnapshotFormat::Cloudfall;
  if (text_or_empty(f, "/Header", "Code") == "SWIFT" || f.has_attribute("/Units", kSwiftLength)) return SnapshotFormat::Swift;
  if (f.has_attribute("/Header", "NumPart_ThisFile") || f.has_attribute("/Header", "NumPart_Total"))
    return SnapshotFormat::Gadget4;
  throw FileProblem(f.about("not a snapshot this plugin reads: no /Header with NumPart_Total or NumPart_ThisFile "
                            "(cloudfall, GADGET and SWIFT snapshots have one)"));
}

FileUnits units_from(double length_cm, double mass_g, double velocity_cm_s, const std::string& source) {
  FileUnits u;
  u.length_cm = length_cm;
  u.mass_g = mass_g;
  u.velocity_cm_s = velocity_cm_s;
  u.specific_energy_erg_g = velocity_cm_s * velocity_cm_s;
  u.density_g_cm3 = mass_g / (length_cm * length_cm * length_cm);
  u.source = source;
  return u;
}

FileUnits read_units(const Hdf5Reader& f, SnapshotFormat format) {
  FileUnits u;
  if (format == SnapshotFormat::Cloudfall) {
    u.length_cm = f.real("/Units", "length_cm");
    u.mass_g = f.real("/Units", "mass_g");
    u.velocity_cm_s = f.real("/Units", "velocity_cm_s");
    u.specific_energy_erg_g = f.real("/Units", "specific_energy_erg_g");
    u.density_g_cm3 = f.real("/Units", "density_g_cm3");
    u.source = "/Units";
  } else if (format == SnapshotFormat::Gadget4) {
    const char* group = has_all(f, "/Parameters", kGadgetUnits) ? "/Parameters"
                        : has_all(f, "/Header", kGadgetUnits)   ? "/Header"
                                                                : nullptr;
    if (!group)
      throw FileProblem(f.about("unknown units: neither /Parameters (GADGET-4) nor /Header (older files) has all of "
                                "UnitLength_in_cm, UnitMass_in_g and UnitVelocity_in_cm_per_s; give length_unit, "
                                "mass_unit and velocity_unit"));
    u = units_from(f.real(group, kGadgetUnits[0]), f.real(group, kGadgetUnits[1]), f.real(group, kGadgetUnits[2]), group);
  } else {
    if (!f.has_attribute("/Units", kSwiftLength) || !f.has_attribute("/Units", kSwiftMass) ||
        !f.has_attribute("/Units", kSwiftTime))
      throw FileProblem(f.about(std::string("unknown units: no /Units group with '") + kSwiftLength + "', '" +
                                kSwiftMass + "' and '" + kSwiftTime +
                                "' (SWIFT then takes its parameter file's units, which the file does not hold); "
                                "give length_unit, mass_unit and velocity_unit"));
    const double L = f.real("/Units", kSwiftLength), t = f.real("/Units", kSwiftTime);
    u = units_from(L, f.real("/Units", kSwiftMass), L / t, "/Units");
    if (f.has_attribute("/Units", kSwiftTemperature)) u.temperature_K = f.real("/Units", kSwiftTemperature);
  }
  const std::pair<const char*, double> values[] = {{"length", u.length_cm},
                                                   {"mass", u.mass_g},
                                                   {"velocity", u.velocity_cm_s},
                                                   {"specific energy", u.specific_energy_erg_g},
                                                   {"density", u.density_g_cm3},
                                                   {"temperature", u.temperature_K}};
  for (const auto& [what, v] : values)
    if (!(std::isfinite(v) && v > 0))
      throw FileProblem(f.about("unknown units: the " + std::string(what) + " unit in " + u.source + " is " + number(v) +
                                ", not a positive number; give length_unit, mass_unit and velocity_unit"));
  return u;
}

void refuse_cosmological(const Hdf5Reader& f, SnapshotFormat format) {
  if (format == SnapshotFormat::Cloudfall) return;
  std::string why;
  const auto comoving = first_value(f, {{"/Parameters", "ComovingIntegrationOn"}});
  const auto cosmological_run = first_value(f, {{"/Cosmology", "Cosmological run"}});
  const auto redshift = first_value(f, {{"/Header", "Redshift"}, {"/Cosmology", "Redshift"}});
  const auto hubble = first_value(f, {{"/Header", "HubbleParam"}, {"/Parameters", "HubbleParam"}, {"/Cosmology", "h"}});
  if (comoving && *comoving != 0) why = "ComovingIntegrationOn = " + number(*comoving) + " in /Parameters";
  else if (cosmological_run && *cosmological_run != 0) why = "/Cosmology has 'Cosmological run' = " + number(*cosmological_run);
  else if (redshift && *redshift != 0 && hubble && *hubble != 1)
    why = "Redshift = " + number(*redshift) + " with HubbleParam = " + number(*hubble);
  if (why.empty()) return;
  throw FileProblem(f.about("a cosmological snapshot (" + why +
                            "): its comoving coordinates, sqrt(a)-scaled velocities and h-scaled units are not "
                            "converted, and cloudfall runs are not cosmological; convert it to physical units "
                            "first"));
}

const DatasetNames& dataset_names(SnapshotFormat f) {
  static const DatasetNames cloudfall{{"InternalEnergy"}, {"Temperature"}, {"SmoothingLength"}, {"Density"}, {"Softening"}};
  static const DatasetNames gadget{{"InternalEnergy"}, {"Temperature"}, {"SmoothingLength"}, {"Density"}, {}};
  // SWIFT's snapshots use the plural names, its initial-condition files GADGET's singular ones.
  static const DatasetNames swift{{"InternalEnergies", "InternalEnergy"},
                                  {"Temperatures", "Temperature"},
                                  {"SmoothingLengths", "SmoothingLength"},
                                  {"Densities", "Density"},
                                  {}};
  return f == SnapshotFormat::Cloudfall ? cloudfall : f == SnapshotFormat::Swift ? swift : gadget;
}

bool cloudfall_fixed_dataset(bool gas, const std::string& name) {
  static const std::vector<std::string> common{"ParticleIDs", "Coordinates", "Velocities", "Acceleration", "Masses",
                                               "Potential"};
  static const std::vector<std::string> gas_only{"SmoothingLength", "Density",     "InternalEnergy",    "Pressure",
                                                 "Temperature",     "SoundSpeed", "InternalEnergyRate"};
  const auto in = [&](const std::vector<std::string>& v) { return std::find(v.begin(), v.end(), name) != v.end(); };
  return in(common) || (gas ? in(gas_only) : name == "Softening");
}

SmoothingConvention smoothing_convention(const Hdf5Reader& f, SnapshotFormat format, std::optional<double> kernel_gamma) {
  if (format == SnapshotFormat::Cloudfall) return {1.0, "h as stored (cloudfall's own: support 2h)"};
  if (format == SnapshotFormat::Gadget4)
    return {0.5, "h = SmoothingLength / 2 (GADGET's smoothing length is the kernel's support radius, 2h)"};
  double gamma = kSwiftDefaultGamma;
  std::string from = "no /HydroScheme 'Kernel function': SWIFT's default cubic spline assumed";
  if (kernel_gamma) {
    gamma = *kernel_gamma;
    from = "kernel_gamma from the run file";
  } else if (f.has_attribute("/HydroScheme", "Kernel function")) {
    const std::string kernel = f.text("/HydroScheme", "Kernel function");
    bool known = false;
    for (const auto& [name, g] : kSwiftKernelGamma)
      if (kernel == name) gamma = g, known = true;
    if (!known)
      throw FileProblem(f.about("/HydroScheme 'Kernel function' is '" + kernel +
                                "', whose support H/h is not known here; give kernel_gamma"),
                        "kernel_gamma");
    from = "'" + kernel + "' in /HydroScheme";
  }
  return {0.5 * gamma, "h = " + number(gamma) + " x SmoothingLength / 2 (SWIFT's kernel support is gamma h; " + from + ")"};
}

}  // namespace cloudfall::snapshot_ic
