// Checkpoints: everything a run needs to continue exactly (issue 10 "Checkpoints").
//
// A checkpoint is a snapshot file (the same /Header, /Units, /Config and /PartTypeN groups, with
// every registered field, output or not) plus a /Checkpoint group:
//   attributes FormatVersion, CodeVersion;
//   /Checkpoint/Core      the core's bookkeeping as a record (time, dt, step, radiated energy,
//                         snapshot and checkpoint counters, stats.csv length (and sinks.csv's,
//                         timebins.csv's when the run writes them), wall time, ...);
//   /Checkpoint/Metrics   the metrics' names, docs and last values, as a record;
//   /Checkpoint/Modules/NN_NAME   each module's saved state (Module::save_state), in the order
//                         of ModuleSet::all(), with attributes role and plugin. A per-particle
//                         entry (ModuleState::put_particles) is a field of the particles instead,
//                         "CheckpointRecordNN_KEY" of its type's /PartTypeN, and in the record a
//                         text "__particles__.KEY" = "TYPE COMPONENTS FIELD" (format 2), so that
//                         it follows the particles to whichever rank gets them on resume.
// A record (ModuleState) is one dataset per key: a scalar or 1-D int64/float64 dataset, or a
// uint8 dataset for text, with attributes key and kind, so reals are stored bit for bit.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "cloudfall/module_state.hpp"
#include "cloudfall/particles.hpp"
#include "cloudfall/units.hpp"
#include "cloudfall_core/simulation.hpp"

namespace cloudfall::core {

// Bumped whenever the layout or the core record's keys change.
constexpr int kCheckpointFormat = 2;  // 2: per-particle records as fields

struct CheckpointModule {
  std::string role, plugin;
  ModuleState state;
};

struct Checkpoint {
  std::string code_version;
  int format = kCheckpointFormat;
  std::string config_yaml;  // the resolved configuration
  UnitSystem units;
  ModuleState core;         // the core's bookkeeping (keys: run_loop.cpp)
  ModuleState metrics;      // names (text, one per line), docs (text, one per line), values (reals)
  std::vector<CheckpointModule> modules;
};

// Every module's saved state (Module::save_state), in the order of ms.modules.
std::vector<CheckpointModule> save_module_states(const ModuleSet& ms, const State& s);

// "checkpoint_0003.h5"
std::string checkpoint_name(int index);

// Writes through a temporary name in the same folder and renames into place; throws
// cloudfall::Error naming the file (a full disk among the causes), leaving no partial file.
void write_checkpoint(const std::string& path, const Particles& particles, const Checkpoint& c);

// Reads the whole file, particles included (into `particles`, every field declared as read).
// Throws cloudfall::Error naming the file and what is wrong with it.
Checkpoint read_checkpoint(const std::string& path, Particles& particles);

// The modules' per-particle entries (ModuleState::put_particles) moved into fields of a copy of the
// particles, each entry replaced in its record by a text marker "TYPE COMPONENTS FIELD" ("- 0 -":
// empty). Returns whether there were any (else `copy` is untouched). Collective.
bool move_entries_to_fields(Checkpoint& c, Particles& copy, const Particles& particles);

// The modules' per-particle record entries (ModuleState::put_particles), which write_checkpoint
// stores as fields of the particles: moved back from the fields of `particles` (after the core
// kept this rank's share of them) into the records, and the fields removed.
void take_particle_entries(Checkpoint& c, Particles& particles, const std::string& path);

}  // namespace cloudfall::core
