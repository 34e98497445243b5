// Exact comparisons for the module-state round trip (test_module_state.cpp): particle arrays and
// module records bit for bit, and the first difference named when they differ.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "cloudfall/module_state.hpp"
#include "cloudfall/particles.hpp"

namespace module_state_test {

// Every module's record, in the order of ModuleSet::all(): (plugin name, record).
using Records = std::vector<std::pair<std::string, cloudfall::ModuleState>>;

bool same_bits(double a, double b);

// Copies every fixed and registered field of `from` into `to`, whose fields are already declared;
// throws if the registered fields differ.
void copy_particles(const cloudfall::Particles& from, cloudfall::Particles& to);

// Empty when the two stores hold the same bits in every field; else the first difference.
std::string first_particle_difference(const cloudfall::Particles& a, const cloudfall::Particles& b);

// Empty when equal; else the first key that differs (or is missing) and how.
std::string first_difference(const cloudfall::ModuleState& a, const cloudfall::ModuleState& b);

// Wall-clock measurements differ between any two runs: records named wall_clock.*, metrics
// named *seconds (docs/design.md "Module state for checkpoints").
cloudfall::ModuleState without_wall_clock(const cloudfall::ModuleState& r);
bool is_wall_clock_metric(const std::string& name);

}  // namespace module_state_test
