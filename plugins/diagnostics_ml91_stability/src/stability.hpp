// The stability estimates of ML91 sec. 7 (docs/physics/stability.md §§1-5) for a cloud of
// mass M and radius R in code units (G = M = R = 1 when M and R are the code units).
#pragma once

#include <string>

namespace cloudfall::ml91 {

struct CloudState {
  double mass = 1;         // M (code)
  double radius = 1;       // R (code)
  double temperature = 0;  // K
  double mu = 2.33;        // mean molecular weight
  double omega = 0;        // solid-body angular velocity (code)
  double zeta_per_kelvin_per_mu = 0;  // R0 / (G M / R) in code units per K: UnitSystem::zeta_per_kelvin(1)
  double time_unit_yr = 0;            // tau in years (for the physical times)
};

struct Stability {
  double zeta = 0;             // eq. 7.4: T R R0 / (G M mu)
  double alpha = 0;            // eq. 7.5 with the given gamma
  double beta = 0;             // eq. 7.6: R v_e^2 / (3 G M)
  double alpha_beta = 0;
  std::string mhn_region;      // Miyama, Hayashi & Narita (1984)
  double lambda_c = 0;         // eq. 7.3: 3.63 R (gamma zeta)^1/2, code length
  double mc_sphere = 0;        // eq. 7.3: M_c / M = 17.45 (gamma zeta)^3/2
  double mc_sphere_g1 = 0, mc_sphere_g53 = 0;  // the same for gamma = 1 and 5/3 (the paper mixes them)
  double mc_disk = 0;          // eq. 7.8: thin disk M_c / M = 1.17 pi gamma^2 zeta^2
  double mc_disk_g1 = 0;
  double toomre_q_centre = 0;  // eq. 7.12: Maclaurin disk Q ~ 2 zeta^1/2 at the centre
  double t_ff = 0;             // (3 pi / 32 G rho)^1/2 with rho = 3M / (4 pi R^3), code time
  double rotation_period = 0;  // 2 pi / Omega (2 pi R / v_e), code time; infinity without rotation
};

Stability stability(const CloudState& c, double gamma);

// "fragmenting disk" (ab < 0.12), "non-fragmenting disk" (0.12-0.2), "equilibrium with external pressure" (> 0.2)
std::string mhn_region(double alpha_beta);

}  // namespace cloudfall::ml91
