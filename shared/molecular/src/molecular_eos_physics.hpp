// Thermodynamics of a H / H2 / He gas, Monaghan & Lattanzio (1991, ApJ 375, 177) sec. 3.
// Everything in cgs; temperatures in K. Equation numbers are ML91's; "molecular_eos.md §N" is
// the project's reference (docs/physics/molecular_eos.md).
#pragma once

namespace cloudfall::molecular {

// molecular_eos.md §9(1): the paper's EOS uses equilibrium ortho/para (eq. 3.9); the common
// alternative is a frozen 3:1 ortho:para mixture.
enum class OrthoPara { equilibrium, frozen_3to1 };

struct MolecularGasParams {
  double X = 0.75;  // hydrogen mass fraction (ML91 sec. 3)
  double Y = 0.25;  // helium mass fraction
  OrthoPara ortho_para = OrthoPara::equilibrium;
};

// Mean rotational level energy of H2 in K (k f_tot is the rotational energy, eqs. 3.6-3.9)
// and its temperature derivative d f_tot/dT (dimensionless).
struct RotationalEnergy {
  double f = 0.0;
  double df_dT = 0.0;
};

inline constexpr int rotational_j_max = 40;  // molecular_eos.md §4: ample up to 1e4 K

// eq. 3.4, solved as y = 2/(1 + sqrt(1 + 4/K)); 0 where exp(-52490/T) would underflow.
double dissociation_fraction(double T, double rho, const MolecularGasParams& gas);
// d y / d T at fixed rho and d y / d rho at fixed T (from eq. 3.4).
double dissociation_fraction_dT(double y, double T);
double dissociation_fraction_drho(double y, double rho);

// eqs. 3.6-3.9 with the ortho/para treatment of gas.ortho_para.
RotationalEnergy rotational_energy(double T, OrthoPara mode);
double f_tot(double T, OrthoPara mode = OrthoPara::equilibrium);
// Equilibrium ortho fraction 3 z_o / (z_p + 3 z_o) (molecular_eos.md §4 sanity value 0.439 at 70 K).
double ortho_fraction_equilibrium(double T);

// eq. 3.10: energy of one H2 molecule [erg], and dE/dT [erg/K].
double energy_h2(double T, OrthoPara mode = OrthoPara::equilibrium);
double energy_h2_dT(double T, OrthoPara mode = OrthoPara::equilibrium);

// eq. 3.1 split as u = a(T) + y b(T), with E(H2) supplied by the caller (exact or tabulated).
// a = R0 T 3Y/8 + X E/(2 m_H);   b = X [3/2 R0 T + D0/(2 m_H) - E/(2 m_H)].
double internal_energy_from_parts(double T, double y, double e_h2, const MolecularGasParams& gas);

// eq. 3.1: specific internal energy [erg/g] at (T, rho), y from eq. 3.4.
double u_of_T(double T, double rho, const MolecularGasParams& gas);
// (d u / d T) at fixed rho [erg/(g K)], including dissociation.
double du_dT(double T, double rho, const MolecularGasParams& gas);

// eq. 3.12: 1/mu = X(1+y)/2 + Y/4.
double mean_molecular_weight(double y, const MolecularGasParams& gas);
// eq. 3.11: P = rho R0 T / mu [erg/cm^3].
double pressure(double T, double rho, const MolecularGasParams& gas);
// gamma_u = 1 + P/(rho u), so that P = (gamma_u - 1) rho u (molecular_eos.md §7).
double gamma_u(double T, double rho, const MolecularGasParams& gas);

// Adiabatic index of the equilibrium gas, Gamma_1 = (d ln P / d ln rho) at constant entropy
// (du = P/rho^2 drho), from the analytic partial derivatives of eqs. 3.1, 3.4, 3.11:
//   Gamma_1 = (rho/P) [P_rho - P_T u_rho/u_T + (P/rho^2) P_T/u_T].
// It equals gamma_cv of molecular_eos.md §7 when y = 0 and 5/3 for cold or atomic gas.
// c_s^2 = Gamma_1 P / rho.
struct ThermoDerivatives {
  double u_T = 0.0;    // (du/dT)_rho
  double u_rho = 0.0;  // (du/drho)_T
  double P_T = 0.0;    // (dP/dT)_rho
  double P_rho = 0.0;  // (dP/drho)_T
};
ThermoDerivatives thermo_derivatives(double T, double rho, double e_h2, double e_h2_dT,
                                     const MolecularGasParams& gas);
double gamma_from_derivatives(double P, double rho, const ThermoDerivatives& d);
double adiabatic_index(double T, double rho, const MolecularGasParams& gas);

}  // namespace cloudfall::molecular
