#include "stability.hpp"

#include <cmath>
#include <limits>

#include <cloudfall/units.hpp>

namespace cloudfall::ml91 {

std::string mhn_region(double ab) {
  if (ab > 0.2) return "region 1 (alpha*beta > 0.2): equilibrium cloud if there is an external pressure";
  if (ab > 0.12) return "region 2 (0.12 < alpha*beta < 0.2): contraction to a non-fragmenting disk";
  return "region 3 (alpha*beta < 0.12): a fragmenting disk";
}

Stability stability(const CloudState& c, double gamma) {
  using constants::pi;
  Stability s;
  const double G = 1.0;
  s.zeta = c.temperature * c.zeta_per_kelvin_per_mu / c.mu * c.radius / c.mass;  // eq. 7.4
  s.alpha = 5.0 * s.zeta / (3.0 * (gamma - 1.0));                                // eq. 7.5
  const double v_e = c.omega * c.radius;
  s.beta = c.radius * v_e * v_e / (3.0 * G * c.mass);                            // eq. 7.6
  s.alpha_beta = s.alpha * s.beta;
  s.mhn_region = mhn_region(s.alpha_beta);
  auto mc = [&](double g) { return 17.45 * std::pow(g * s.zeta, 1.5); };         // eq. 7.3
  s.lambda_c = 3.63 * c.radius * std::sqrt(gamma * s.zeta);
  s.mc_sphere = mc(gamma);
  s.mc_sphere_g1 = mc(1.0);
  s.mc_sphere_g53 = mc(5.0 / 3.0);
  s.mc_disk = 1.17 * pi * gamma * gamma * s.zeta * s.zeta;                       // eq. 7.8
  s.mc_disk_g1 = 1.17 * pi * s.zeta * s.zeta;
  s.toomre_q_centre = 2.0 * std::sqrt(s.zeta);                                   // eq. 7.12 at r = 0
  const double rho = 3.0 * c.mass / (4.0 * pi * std::pow(c.radius, 3));
  s.t_ff = std::sqrt(3.0 * pi / (32.0 * G * rho));
  s.rotation_period = c.omega > 0 ? 2.0 * pi / c.omega : std::numeric_limits<double>::infinity();
  return s;
}

}  // namespace cloudfall::ml91
