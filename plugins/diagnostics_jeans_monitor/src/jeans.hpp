// Jeans-mass resolution (Bate & Burkert 1997): fragments are resolved while the local Jeans mass
// exceeds about twice the mass of one particle's neighbour sphere.
#pragma once

#include <cmath>

namespace cloudfall::jeans {

// M_J = pi^(5/2) c^3 / (6 G^(3/2) rho^(1/2)) with the isothermal sound speed c^2 = P / rho (code units, G = 1).
inline double jeans_mass(double P, double rho) {
  if (!(rho > 0) || !(P > 0)) return INFINITY;
  const double c = std::sqrt(P / rho);
  return std::pow(M_PI, 2.5) * c * c * c / (6.0 * std::sqrt(rho));
}

// Resolved when M_J / (factor * neighbours * m) >= 1.
inline double resolution_ratio(double P, double rho, double m, double neighbours, double factor) {
  return jeans_mass(P, rho) / (factor * neighbours * m);
}

}  // namespace cloudfall::jeans
