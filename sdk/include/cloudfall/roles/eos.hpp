// Role: equation of state. Temperature is a state variable; u(T, rho) may be non-linear (molecular gas).
#pragma once

#include "cloudfall/module.hpp"

namespace cloudfall {

class CLOUDFALL_API Eos : public Module {
 public:
  static constexpr const char* role = "eos";
  static RoleInfo role_info() {
    return {role, role, "eos", "equation of state: P, c_s and T from rho and u", false, 1, {Stage::Eos},
            &is_role_instance<Eos>};
  }
  ~Eos() override;
  void run_stage(Stage st, State& s) override;
  // False when u is not evolved but follows T (isothermal gas).
  virtual bool evolves_energy() const { return true; }
  // Set u from the initial T where u is NaN (or T from u where u was given); rho is known.
  virtual void initialise(State& s) = 0;
  // P, c_s and T of every gas particle from rho and u (OpenMP inside); Stage::Eos of each evaluation.
  virtual void update(State& s) = 0;
  // Specific energy (code units) of gas at T [K] and density rho (code units), and the inverse.
  virtual double u_of_T(double T, double rho) const = 0;
  virtual double T_of_u(double u, double rho) const = 0;
  // Mean molecular weight at (T, rho).
  virtual double mean_molecular_weight(double T, double rho) const = 0;
};

}  // namespace cloudfall
