// `sphere`: the paper's smooth cloud, a body-centred-cubic lattice cut to a ball (ML91 §8, §10.3); or that
// ball stretched radially to rho ~ 1/r (Evrard 1988).
#pragma once

#include <cloudfall/params.hpp>
#include <cloudfall/roles/initial_conditions.hpp>

namespace cloudfall::plugins {

class SphereIC final : public InitialConditions {
 public:
  static ParamSpec describe();
  SphereIC(const Params& params, const RunContext& context);
  void generate(ParticleBuilder& builder, const State& state) override;
  std::size_t particle_count() const override;

 private:
  double surface_density() const;  // rho0 of the background's ratio: the cloud's density at R
  double background_ratio() const;  // rho_bg / rho0; 0: no background
  Params params_;
  double radius_, mass_, temperature_;
  Vec3 offset_;
  bool inverse_r_;
};

}  // namespace cloudfall::plugins
