// The parameters of the `sph` hydro module, resolved (see sph_hydro.cpp for their declaration).
#pragma once

namespace cloudfall::sph {

enum class Smoothing {
  Global,   // one h for all particles, reset every step so the median neighbour count is `neighbours`
  Adaptive  // h_i = eta_h (m_i / rho_i)^(1/d) iterated with rho_i, grad-h terms Omega_i
};

struct Settings {
  Smoothing smoothing = Smoothing::Global;
  int dimensions = 3;
  double neighbours = 50;     // target neighbour count (self included)
  double alpha = 1.0;         // eq. 2.4
  double beta = 2.0;          // eq. 2.4
  double eta2 = 0.01;         // eq. 2.5: eta^2 = eta2 * h^2
  double conduction = 0.25;   // eq. 2.10: g (0 = off)
  double courant = 0.3;       // Monaghan (1989) Courant coefficient
  double force_factor = 0.25; // coefficient of (h/|a|)^(1/2)
  double h_tolerance = 1e-6;  // adaptive: relative change of h at which the iteration stops
  int h_max_iterations = 64;  // adaptive: iterations before a particle is reported unconverged
};

// eta_h of the adaptive mode such that the kernel support (radius 2h) holds `neighbours` particles
// at uniform density: (4 pi / 3)(2 eta)^3 = N (3D), pi (2 eta)^2 = N (2D), 2 (2 eta) = N (1D).
double eta_for_neighbours(double neighbours, int dimensions);

}  // namespace cloudfall::sph
