// Start-up tables for the molecular EOS (ML91 sec. 3; docs/physics/molecular_eos.md §8).
//
// Design: the density enters eq. 3.1 only through y(T, rho), a closed form (eq. 3.4: one exp and
// one sqrt), while the costly part is E(H2)(T) (eqs. 3.6-3.10: ~40 exponentials). So, as
// docs/physics/molecular_eos.md §8 describes, only the T-dependent H2 level energy is tabulated -- on a uniform
// ln T grid, as a monotone (Fritsch-Carlson limited) cubic Hermite with exact node slopes -- and
// u(T, rho) = R0 T (3/2 X y + 3/8 Y) + X y D0/(2 m_H) + X (1-y) E(H2)/(2 m_H) is assembled from it.
// This is exact in rho (no interpolation across the steep dissociation front) and, with the
// default 100 points per decade, reproduces the direct eq. 3.1 to 2e-8 relative (T(u) to 1.3e-8).
//
// T(u, rho) inverts that u(T) at fixed rho (monotone in T) by safeguarded Newton on ln u in ln T,
// inside a bracket. States outside [T_min, T_max] are clamped to the edge and counted.
#pragma once

#include <atomic>
#include <cstdint>

#include "molecular_eos_physics.hpp"
#include "uniform_hermite.hpp"

namespace cloudfall::molecular {

struct MolecularTableOptions {
  double T_min = 1.0;          // K, lower edge of the table (and T floor of T(u, rho))
  double T_max = 1.0e5;        // K, upper edge
  int points_per_decade = 100; // accuracy parameter: nodes per decade of T
};

// Thermodynamic state at (T, rho) [cgs].
struct MolecularState {
  double T = 0.0;       // K
  double u = 0.0;       // erg/g, eq. 3.1
  double y = 0.0;       // eq. 3.4
  double mu = 0.0;      // eq. 3.12
  double P = 0.0;       // erg/cm^3, eq. 3.11
  double gamma = 0.0;   // Gamma_1, isentropic d ln P/d ln rho (see molecular_eos_physics.hpp)
  double c_s = 0.0;     // cm/s, sqrt(Gamma_1 P/rho)
};

class MolecularTable {
public:
  MolecularTable(const MolecularGasParams& gas, const MolecularTableOptions& options);
  MolecularTable(const MolecularTable&) = delete;
  MolecularTable& operator=(const MolecularTable&) = delete;

  const MolecularGasParams& gas() const { return gas_; }
  const MolecularTableOptions& options() const { return options_; }
  double T_min() const { return options_.T_min; }
  double T_max() const { return options_.T_max; }

  // E(H2) [erg] and dE/dT [erg/K]; outside [T_min, T_max] the direct eq. 3.10 is used.
  double energy_h2(double T) const;
  double energy_h2_dT(double T) const;

  double u(double T, double rho) const;             // eq. 3.1 [erg/g]
  double du_dT(double T, double rho) const;          // (du/dT)_rho
  MolecularState state(double T, double rho) const;  // u, y, mu, P, Gamma_1, c_s at (T, rho)

  // Inverse of u(T, rho) at fixed rho. T_guess > 0 (e.g. the particle's previous T) speeds it
  // up. Results outside [T_min, T_max], and non-finite or non-positive inputs, are clamped and
  // counted in out_of_range_count(); the result is never NaN.
  double T_of_u(double u, double rho, double T_guess = 0.0) const;

  std::uint64_t out_of_range_count() const { return out_of_range_.load(std::memory_order_relaxed); }
  void reset_out_of_range_count() { out_of_range_.store(0, std::memory_order_relaxed); }
  void set_out_of_range_count(std::uint64_t count) { out_of_range_.store(count, std::memory_order_relaxed); }

private:
  struct EnergyAndSlope {
    double e = 0.0;    // E(H2) [erg]
    double e_T = 0.0;  // dE/dT [erg/K]
  };
  EnergyAndSlope h2_energy(double T) const;
  void count_out_of_range() const { out_of_range_.fetch_add(1, std::memory_order_relaxed); }

  MolecularGasParams gas_;
  MolecularTableOptions options_;
  // g(ln T) = f_rot(T) + theta_vib/(exp(theta_vib/T) - 1) in K: E(H2) = k (3/2 T + g).
  interpolation::UniformHermite internal_levels_;
  mutable std::atomic<std::uint64_t> out_of_range_{0};
};

}  // namespace cloudfall::molecular
