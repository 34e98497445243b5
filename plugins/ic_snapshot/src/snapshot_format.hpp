// The three snapshot layouts this plugin reads (README.md "Formats"): how each is recognised,
// where it keeps its units, what it calls its datasets and what its smoothing length means.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "hdf5_reader.hpp"

namespace cloudfall::snapshot_ic {

enum class SnapshotFormat { Auto, Cloudfall, Gadget4, Swift };
const char* format_name(SnapshotFormat f);  // "cloudfall", "gadget4", "swift" ("auto")

// cloudfall: /Header CodeVersion and /Units length_cm; SWIFT: /Header Code = "SWIFT" or /Units with
// "Unit length in cgs (U_L)"; GADGET: any other /Header with NumPart_ThisFile or NumPart_Total.
// Throws FileProblem when none fits.
SnapshotFormat detect_format(const Hdf5Reader& f);

// The cgs value of the file's unit of each quantity it stores.
struct FileUnits {
  double length_cm = 0, mass_g = 0, velocity_cm_s = 0;
  double specific_energy_erg_g = 0, density_g_cm3 = 0;
  double temperature_K = 1;
  std::string source;  // where they came from, for the log ("/Parameters", "the run file", ...)
};
// From a length, mass and velocity unit (cgs): specific energy v^2, density M/L^3, T in K.
FileUnits units_from(double length_cm, double mass_g, double velocity_cm_s, const std::string& source);
// The units the file records. cloudfall: /Units (its code units); GADGET: UnitLength_in_cm,
// UnitMass_in_g, UnitVelocity_in_cm_per_s in /Parameters (GADGET-4), else in /Header (older
// files); SWIFT: /Units U_L, U_M, U_t (v = U_L/U_t) and U_T. Throws FileProblem ("unknown units")
// when the file has none.
FileUnits read_units(const Hdf5Reader& f, SnapshotFormat format);

// Refuses a cosmological file: GADGET's ComovingIntegrationOn, SWIFT's /Cosmology "Cosmological
// run", or any non-zero Redshift with a HubbleParam other than 1. Its comoving positions,
// sqrt(a)-scaled velocities and h-scaled units are not converted.
void refuse_cosmological(const Hdf5Reader& f, SnapshotFormat format);

// Candidate dataset names of each quantity, the first present wins.
struct DatasetNames {
  std::vector<std::string> energy, temperature, smoothing, density;
  std::vector<std::string> softening;  // of the other particle types (cloudfall's own only)
};
const DatasetNames& dataset_names(SnapshotFormat f);

// The datasets cloudfall writes for every particle of a type (its fixed fields: for the gas
// ParticleIDs, Coordinates, ..., InternalEnergyRate; for the others ParticleIDs, Coordinates,
// Velocities, Acceleration, Masses, Softening, Potential), as opposed to the registered fields
// modules declare.
bool cloudfall_fixed_dataset(bool gas, const std::string& name);

// cloudfall's h (Monaghan's, kernel support 2h) = factor x the file's smoothing length.
struct SmoothingConvention {
  double factor = 1;
  std::string note;  // for the log
};
// cloudfall: 1. GADGET: its SmoothingLength is the kernel's support radius H, so 1/2. SWIFT: its h
// has support H = gamma h with the kernel's own gamma (`kernel_gamma`, else from /HydroScheme
// "Kernel function", else the cubic spline's), so gamma/2. Throws FileProblem at `kernel_gamma`
// for a SWIFT kernel whose gamma is not known.
SmoothingConvention smoothing_convention(const Hdf5Reader& f, SnapshotFormat format,
                                         std::optional<double> kernel_gamma);

}  // namespace cloudfall::snapshot_ic
