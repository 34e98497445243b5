#include "molecular_eos_physics.hpp"

#include <cmath>

#include "molecular_constants.hpp"

namespace cloudfall::molecular {
namespace {

namespace c = constants;

// exp(-x) is set to zero beyond this (docs/physics/molecular_eos.md §3: "y = 0 when 52490/T > 700").
constexpr double exp_underflow_argument = 700.0;

// Weighted level sums over J of w_J = (2J+1) exp(-(e_J - e_ref)/T), e_J = J(J+1) theta_rot,
// with energies measured from the lowest level of the species (e_ref) so that z >= 1.
struct LevelSums {
  double z = 0.0;    // sum w
  double e1 = 0.0;   // sum w e     (e measured from e_ref)
  double e2 = 0.0;   // sum w e^2
  void add(double weight, double e, double T) {
    const double x = e / T;
    if (x > exp_underflow_argument) return;
    const double w = weight * std::exp(-x);
    z += w;
    e1 += w * e;
    e2 += w * e * e;
  }
  double mean() const { return e1 / z; }
  double variance() const { return e2 / z - mean() * mean(); }
};

double level_energy(int J) { return J * (J + 1) * c::theta_rot; }

// Vibrational energy per molecule in K, theta_vib/(exp(theta_vib/T) - 1) (eq. 3.10).
double vibrational_energy(double T) {
  const double x = c::theta_vib / T;
  return x > exp_underflow_argument ? 0.0 : c::theta_vib / std::expm1(x);
}

// d/dT of vibrational_energy: x^2 e^x/(e^x - 1)^2 (docs/physics/molecular_eos.md §4).
double vibrational_heat_capacity(double T) {
  const double x = c::theta_vib / T;
  if (x > exp_underflow_argument) return 0.0;
  return x * x / (std::expm1(x) * -std::expm1(-x));
}

}  // namespace

double dissociation_fraction(double T, double rho, const MolecularGasParams& gas) {
  if (!(T > 0.0) || !(rho > 0.0)) return 0.0;
  const double arg = c::saha_temperature / T;
  if (arg > exp_underflow_argument) return 0.0;  // underflow guard
  const double K = c::saha_density / (rho * gas.X) * std::exp(-arg);  // eq. 3.4
  if (!(K > 0.0)) return 0.0;
  return 2.0 / (1.0 + std::sqrt(1.0 + 4.0 / K));  // stable root of y^2 + K y - K = 0
}

double dissociation_fraction_dT(double y, double T) {
  // d/dT of eq. 3.4: y(2-y)/(1-y)^2 dy = K (52490/T^2) dT.
  return y * (1.0 - y) / (2.0 - y) * c::saha_temperature / (T * T);
}

double dissociation_fraction_drho(double y, double rho) {
  return -y * (1.0 - y) / ((2.0 - y) * rho);  // K ∝ 1/rho
}

RotationalEnergy rotational_energy(double T, OrthoPara mode) {
  if (!(T > 0.0)) return {};
  LevelSums para, ortho, mixture;
  const double e_ortho_ground = level_energy(1);
  for (int J = 0; J <= rotational_j_max; ++J) {
    const double e = level_energy(J);
    const double degeneracy = 2.0 * J + 1.0;
    if (J % 2 == 0) {
      para.add(degeneracy, e, T);          // eq. 3.6
      mixture.add(degeneracy, e, T);       // nuclear-spin weight 1
    } else {
      ortho.add(degeneracy, e - e_ortho_ground, T);  // eq. 3.7, from J = 1
      mixture.add(3.0 * degeneracy, e, T);           // nuclear-spin weight 3
    }
  }
  const double T2 = T * T;
  if (mode == OrthoPara::equilibrium) {
    // eq. 3.9: f_tot = (z_p f_p + 3 z_o f_o)/(z_p + 3 z_o) = <e> over the spin-weighted levels;
    // d f_tot/dT = (<e^2> - <e>^2)/T^2.
    return {mixture.mean(), mixture.variance() / T2};
  }
  // Frozen 3:1 (docs/physics/molecular_eos.md §4): f = 0.25 f_p + 0.75 (f_o - 2 theta_rot).
  return {0.25 * para.mean() + 0.75 * ortho.mean(),
          (0.25 * para.variance() + 0.75 * ortho.variance()) / T2};
}

double f_tot(double T, OrthoPara mode) { return rotational_energy(T, mode).f; }

double ortho_fraction_equilibrium(double T) {
  if (!(T > 0.0)) return 0.0;
  LevelSums para, ortho;
  for (int J = 0; J <= rotational_j_max; ++J)
    (J % 2 == 0 ? para : ortho).add(2.0 * J + 1.0, level_energy(J), T);
  return 3.0 * ortho.z / (para.z + 3.0 * ortho.z);
}

double energy_h2(double T, OrthoPara mode) {
  if (!(T > 0.0)) return 0.0;
  // eq. 3.10: E(H2) = k [3/2 T + f_tot + theta_vib/(exp(theta_vib/T) - 1)]
  return c::k_boltzmann * (1.5 * T + f_tot(T, mode) + vibrational_energy(T));
}

double energy_h2_dT(double T, OrthoPara mode) {
  if (!(T > 0.0)) return 1.5 * c::k_boltzmann;
  return c::k_boltzmann *
         (1.5 + rotational_energy(T, mode).df_dT + vibrational_heat_capacity(T));
}

double internal_energy_from_parts(double T, double y, double e_h2, const MolecularGasParams& gas) {
  // eq. 3.1. The H2 translational energy is the 3/2 kT inside E(H2); the first bracket covers
  // only H atoms (3/2 X y) and He (3/8 Y), so nothing is counted twice (docs/physics/molecular_eos.md §5).
  const double R0 = c::gas_constant;
  return R0 * T * (1.5 * gas.X * y + 0.375 * gas.Y) +
         0.5 * gas.X * y * c::dissociation_energy / c::m_hydrogen +
         gas.X * (1.0 - y) * e_h2 / (2.0 * c::m_hydrogen);
}

double u_of_T(double T, double rho, const MolecularGasParams& gas) {
  if (!(T > 0.0)) return 0.0;
  const double y = dissociation_fraction(T, rho, gas);
  return internal_energy_from_parts(T, y, energy_h2(T, gas.ortho_para), gas);
}

ThermoDerivatives thermo_derivatives(double T, double rho, double e_h2, double e_h2_dT,
                                     const MolecularGasParams& gas) {
  const double R0 = c::gas_constant;
  const double y = dissociation_fraction(T, rho, gas);
  const double y_T = dissociation_fraction_dT(y, T);
  const double y_rho = dissociation_fraction_drho(y, rho);
  // du/dy at fixed T: b = X [3/2 R0 T + D0/(2 m_H) - E/(2 m_H)] (eq. 3.1)
  const double b = gas.X * (1.5 * R0 * T + 0.5 * c::dissociation_energy / c::m_hydrogen -
                            0.5 * e_h2 / c::m_hydrogen);
  const double inv_mu = 1.0 / mean_molecular_weight(y, gas);
  ThermoDerivatives d;
  d.u_T = R0 * (1.5 * gas.X * y + 0.375 * gas.Y) +
          gas.X * (1.0 - y) * e_h2_dT / (2.0 * c::m_hydrogen) + y_T * b;
  d.u_rho = y_rho * b;
  d.P_T = rho * R0 * (inv_mu + 0.5 * T * gas.X * y_T);    // from eqs. 3.11-3.12
  d.P_rho = R0 * T * (inv_mu + 0.5 * rho * gas.X * y_rho);
  return d;
}

double du_dT(double T, double rho, const MolecularGasParams& gas) {
  return thermo_derivatives(T, rho, energy_h2(T, gas.ortho_para),
                            energy_h2_dT(T, gas.ortho_para), gas)
      .u_T;
}

double mean_molecular_weight(double y, const MolecularGasParams& gas) {
  return 1.0 / (0.5 * gas.X * (1.0 + y) + 0.25 * gas.Y);  // eq. 3.12
}

double pressure(double T, double rho, const MolecularGasParams& gas) {
  const double y = dissociation_fraction(T, rho, gas);
  return rho * c::gas_constant * T / mean_molecular_weight(y, gas);  // eq. 3.11
}

double gamma_u(double T, double rho, const MolecularGasParams& gas) {
  return 1.0 + pressure(T, rho, gas) / (rho * u_of_T(T, rho, gas));
}

double gamma_from_derivatives(double P, double rho, const ThermoDerivatives& d) {
  // Adiabatic change: du = (P/rho^2) drho, so dT/drho|_s = (P/rho^2 - u_rho)/u_T.
  return rho / P * (d.P_rho + d.P_T * (P / (rho * rho) - d.u_rho) / d.u_T);
}

double adiabatic_index(double T, double rho, const MolecularGasParams& gas) {
  const auto d = thermo_derivatives(T, rho, energy_h2(T, gas.ortho_para),
                                    energy_h2_dT(T, gas.ortho_para), gas);
  return gamma_from_derivatives(pressure(T, rho, gas), rho, d);
}

}  // namespace cloudfall::molecular
