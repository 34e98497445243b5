// Reads the particles a plan names and adds them to the run, in its code units.
#pragma once

#include <cloudfall/roles/initial_conditions.hpp>

#include <string>
#include <vector>

#include "snapshot_plan.hpp"

namespace cloudfall::snapshot_ic {

struct LoadReport {
  std::vector<std::string> fields;    // registered fields read, "PartType0/Name"
  std::vector<std::string> unread;    // cloudfall files: registered-field datasets no module of the run declares
  std::vector<std::string> absent;    // output fields the run's modules declared that the file lacks (left at 0)
};

// Adds every particle of the plan's types through the builder: positions, velocities, masses (or
// the MassTable entry), IDs (or the builder's numbering with IdPolicy::Renumber), and for the gas
// u or T, h and rho where the plan has them (h converted by the plan's smoothing convention); the
// softening of the other types. For cloudfall's own files also the fields the run's modules
// registered that the file holds under the same name; the report names the file's other
// registered-field datasets (not read: no module declares them) and the declared output fields
// the file lacks. Sets the run's domain when the plan has one.
// Throws FileProblem: a repeated ID, a particle outside the periodic box, a field of another shape.
LoadReport load_particles(const Hdf5Reader& f, const Plan& plan, IdPolicy ids, const UnitSystem& run,
                          ParticleBuilder& builder);

}  // namespace cloudfall::snapshot_ic
