#include "sphere_ic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "bcc_ball.hpp"
#include <cloudfall/ic_helpers.hpp>

namespace cloudfall::plugins {

ParamSpec SphereIC::describe() {
  ParamSpec s("sphere", "sphere on a body-centred-cubic lattice cut at radius R (ML91 sec. 8), uniform or "
                        "stretched radially to rho ~ 1/r");
  declare_common_ic_params(s, 12912);
  s.optional<double>("radius", 1.0, "radius R of the sphere").unit("code").min_exclusive(0.0);
  s.optional<double>("mass", 1.0, "total mass, shared equally by the particles").unit("code").min_exclusive(0.0);
  s.optional_unset<double>("spacing", "lattice cube edge a; if given, `particles` is not used").unit("code")
      .min_exclusive(0.0);
  s.exclusive({"spacing", "particles"});
  s.optional<Vec3>("lattice_offset", Vec3(0, 0, 0),
                   "lattice shift in units of the spacing, each component in [0, 1); (0,0,0) puts a lattice point "
                   "at the centre; (0.375, 0.25, 0) reproduces the paper's 12,912 (README)");
  s.optional<std::string>("profile", "uniform",
                          "density profile: 'uniform' (the lattice as cut, ML91) or 'inverse_r' (rho ~ 1/r, Evrard "
                          "1988: each point at r_u moved radially to R (r_u/R)^(3/2))")
      .choices({"uniform", "inverse_r"});
  s.optional<double>("m2_amplitude", 0.0,
                     "amplitude A of an azimuthal m = 2 density perturbation rho0 [1 + A cos 2 phi] about the z axis "
                     "(the Boss-Bodenheimer test: 0.1); up to 0.9")
      .min(0.0)
      .max(0.9);
  s.optional_unset<double>("internal_energy", "specific internal energy of every particle (instead of temperature)")
      .unit("code")
      .min(0.0);
  s.exclusive({"internal_energy", "temperature"});
  s.optional_unset<double>("background_density_ratio",
                           "density of a low-density background around the cloud over the cloud's rho0 (its density at "
                           "R): particles of the cloud's mass on a coarser bcc lattice out to background_radius, at rest, "
                           "at temperature (or internal_energy) over this ratio, in pressure balance (Bate & Burkert "
                           "1997: 0.01); unset or 0: no background")
      .min(0.0)
      .max(1.0);
  s.optional<double>("background_radius", 2.0,
                     "outer radius of the background in units of the cloud's radius R (with background_density_ratio)")
      .min_exclusive(1.0)
      .max(100.0);
  s.only_with("background_radius", "background_density_ratio");
  return s;
}

SphereIC::SphereIC(const Params& p, const RunContext&)
    : params_(p),
      radius_(p.get<double>("radius")),
      mass_(p.get<double>("mass")),
      temperature_(p.get<double>("temperature")),
      offset_(p.get<Vec3>("lattice_offset")),
      inverse_r_(p.get<std::string>("profile") == "inverse_r") {
  if (p.given("internal_energy") && p.given("temperature"))
    p.error("internal_energy", "give either internal_energy or temperature, not both");
  if (p.given("spacing") && p.given("particles"))
    p.error("spacing", "give either spacing or particles, not both");
  for (int d = 0; d < 3; ++d)
    if (!(offset_[d] >= 0.0 && offset_[d] < 1.0)) p.error("lattice_offset", "each component must be in [0, 1)");
  if (p.has("spacing") && p.get<double>("spacing") > radius_)
    p.error("spacing", "is larger than the radius: the ball would hold at most a few particles");
}

double SphereIC::background_ratio() const {
  return params_.has("background_density_ratio") ? params_.get<double>("background_density_ratio") : 0.0;
}

// rho0 of the background's ratio: the cloud's density at its surface, M/(4 pi R^3/3) uniform (its
// mean density with an m = 2 perturbation), M/(2 pi R^3) for rho ~ 1/r.
double SphereIC::surface_density() const {
  return mass_ / ((inverse_r_ ? 2.0 : 4.0 / 3.0) * constants::pi * radius_ * radius_ * radius_);
}

// With a spacing a, the bcc lattice has 2 points per cube a^3 in the ball's volume; else the count
// nearest the one requested (bcc_ball_with_count): either within a few per cent.
// The background: ratio × rho0 × its volume over the particle mass M/N.
std::size_t SphereIC::particle_count() const {
  double n = static_cast<double>(params_.get<long long>("particles"));
  if (params_.has("spacing"))
    n = 2.0 * 4.0 / 3.0 * constants::pi * std::pow(radius_ / params_.get<double>("spacing"), 3);
  const double ratio = background_ratio();
  const double outer = params_.get<double>("background_radius");
  const double volume = 4.0 / 3.0 * constants::pi * std::pow(radius_, 3) * (outer * outer * outer - 1.0);
  return saturated_count(n + ratio * surface_density() * volume / (mass_ / n));
}

void SphereIC::generate(ParticleBuilder& builder, const State& state) {
  const std::size_t requested = static_cast<std::size_t>(params_.get<long long>("particles"));
  sphere_ic::BccBall ball = params_.has("spacing")
                                ? sphere_ic::bcc_ball_with_spacing(params_.get<double>("spacing"), radius_, offset_)
                                : sphere_ic::bcc_ball_with_count(requested, radius_, offset_);
  if (ball.points.empty()) params_.error("spacing", "no lattice point lies within the radius");
  // Stretched about the lattice's own centre (the ball's centre), then the centre of mass to the origin.
  if (inverse_r_) sphere_ic::stretch_to_inverse_r(ball.points, radius_);
  sphere_ic::perturb_m2(ball.points, params_.get<double>("m2_amplitude"));
  ic::shift_to_centre_of_mass(ball.points);
  const double omega = rotation_omega(params_, state, radius_);
  const double m = mass_ / static_cast<double>(ball.points.size());
  // Either T (the EOS turns it into u) or u (the EOS reports T).
  const bool by_energy = params_.has("internal_energy");
  const double T = by_energy ? std::numeric_limits<double>::quiet_NaN() : temperature_;
  const double u = by_energy ? params_.get<double>("internal_energy") : std::numeric_limits<double>::quiet_NaN();
  const double ratio = background_ratio();
  sphere_ic::BccBall background;
  if (ratio > 0) {
    // 2 points of mass m per cube a^3: a = (2 m / rho_bg)^(1/3). Cut outside the cloud's farthest
    // particle (after its centre-of-mass shift), so that nothing overlaps it.
    const double a_bg = std::cbrt(2.0 * m / (ratio * surface_density()));
    double r_cloud = radius_;
    for (const Vec3& r : ball.points) r_cloud = std::max(r_cloud, r.norm());
    const double outer = params_.get<double>("background_radius") * radius_;
    background = sphere_ic::bcc_shell(a_bg, r_cloud, outer);
    if (background.points.empty())
      params_.error("background_radius", "no background particle (lattice spacing " + std::to_string(a_bg) +
                                             ") lies between the cloud and this radius: raise it or "
                                             "background_density_ratio");
  }
  builder.reserve(builder.count() + ball.points.size() + background.points.size());
  for (const Vec3& r : ball.points) builder.add(r, ic::solid_body_velocity(r, omega), m, T, u);
  // The background at rest, at rho0/rho_bg times the cloud's T (or u): P = rho k T / mu (or
  // (gamma - 1) rho u) is the cloud's at its surface.
  for (const Vec3& r : background.points) builder.add(r, Vec3::Zero(), m, T / ratio, u / ratio);
  if (state.log) {
    std::ostringstream msg;
    msg << "sphere: bcc lattice of spacing " << ball.spacing << " (code length) cut at radius " << radius_
        << (inverse_r_ ? ", stretched radially to rho ~ 1/r" : "")
        << (params_.get<double>("m2_amplitude") > 0 ? ", m = 2 perturbation of amplitude " + std::to_string(params_.get<double>("m2_amplitude")) : "")
        << ": " << ball.points.size() << " particles";
    if (!params_.has("spacing")) msg << " (requested " << requested << ")";
    msg << ", particle mass " << m << ", omega " << omega;
    if (ratio > 0)
      msg << "; background of density ratio " << ratio << " out to " << params_.get<double>("background_radius")
          << " R: " << background.points.size() << " particles, lattice spacing " << background.spacing;
    state.log->info(msg.str());
  }
}

}  // namespace cloudfall::plugins
