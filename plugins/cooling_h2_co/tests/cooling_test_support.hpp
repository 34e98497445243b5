// Shared helpers for the H2/CO cooling tests: Lambda at (n_tot, T) with y from the EOS.
#pragma once

#include "h2_co_cooling_physics.hpp"
#include "molecular_constants.hpp"
#include "molecular_eos_physics.hpp"

namespace cooling_test {

inline const cloudfall::molecular::MolecularGasParams gas{};

// n_tot = rho X / m_H (docs/physics/molecular_eos.md §2)
inline double rho_of_n(double n_tot) {
  return n_tot * cloudfall::molecular::constants::m_hydrogen / gas.X;
}

inline double y_of(double n_tot, double T) {
  return cloudfall::molecular::dissociation_fraction(T, rho_of_n(n_tot), gas);
}

inline cloudfall::cooling::CoolingRates rates(double n_tot, double T,
                                              const cloudfall::cooling::CoolingOptions& o = {}) {
  return cloudfall::cooling::cooling_rates(n_tot, T, y_of(n_tot, T), o);
}

inline double lambda(double n_tot, double T, const cloudfall::cooling::CoolingOptions& o = {}) {
  return rates(n_tot, T, o).total;
}

}  // namespace cooling_test
