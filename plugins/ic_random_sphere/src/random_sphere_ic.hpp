// `random_sphere`: the paper's randomly perturbed uniform sphere (ML91 eq. 8.1, §10.2).
#pragma once

#include <cloudfall/params.hpp>
#include <cloudfall/roles/initial_conditions.hpp>

#include <cstdint>
#include <vector>

namespace cloudfall::plugins {

class RandomSphereIC final : public InitialConditions {
 public:
  static ParamSpec describe();
  RandomSphereIC(const Params& params, const RunContext& context);
  void generate(ParticleBuilder& builder, const State& state) override;

  // eq. 8.1 positions for `n` particles from `seed`, radius R, before the centre-of-mass shift.
  static std::vector<Vec3> positions(std::size_t n, std::uint64_t seed, double radius);

 private:
  Params params_;
  double radius_, mass_, temperature_;
};

}  // namespace cloudfall::plugins
