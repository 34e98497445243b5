// The fields the sink plugin declares on Particles::sinks() (issue 13), with their shapes and
// units, for the tests of the sink output (snapshots, XDMF, sinks.csv; the fixture initial
// conditions gas_and_sink declare them with `sink_fields: true`).
#pragma once

#include <cloudfall/particles.hpp>

#include <vector>

namespace sink_test {

inline std::vector<cloudfall::FieldInfo> sink_fields() {
  return {{"AccretionRadius", 1, "code_length", "accretion radius", true},
          {"FormationTime", 1, "code_time", "time the sink formed", true},
          {cloudfall::kSpinField, 3, "code_mass*code_length*code_velocity", "intrinsic angular momentum", true},
          {"AccretedMass", 1, "code_mass", "mass accreted so far", true},
          {"AccretionRate", 1, "code_mass/code_time", "accretion rate", true}};
}

inline void declare_sink_fields(cloudfall::ParticleSet& sinks) {
  for (const cloudfall::FieldInfo& f : sink_fields()) sinks.declare(f);
}

}  // namespace sink_test
