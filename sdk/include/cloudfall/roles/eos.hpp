// Role: equation of state. Temperature is a state variable; u(T, rho) may be non-linear (molecular gas).
#pragma once

#include "cloudfall/module.hpp"

namespace cloudfall {

class CLOUDFALL_API Eos : public Module {
 public:
  static constexpr Role role = Role::Eos;
  ~Eos() override;
  // False when u is not evolved but follows T (isothermal gas).
  virtual bool evolves_energy() const { return true; }
  // Set u from the initial T where u is NaN (or T from u where u was given); rho is known.
  virtual void initialise(State& s) = 0;
  // P, c_s and T of every particle from rho and u (OpenMP inside).
  virtual void update(State& s) = 0;
  // Specific energy (code units) of gas at T [K] and density rho (code units), and the inverse.
  virtual double u_of_T(double T, double rho) const = 0;
  virtual double T_of_u(double u, double rho) const = 0;
  // Mean molecular weight at (T, rho).
  virtual double mean_molecular_weight(double T, double rho) const = 0;
};

}  // namespace cloudfall
