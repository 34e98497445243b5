// The `ideal_gas` equation of state: P = (gamma - 1) rho u, c_s^2 = gamma P / rho,
// T = (gamma - 1) mu u / R0 (u in physical units).
#pragma once

#include <cloudfall/params.hpp>
#include <cloudfall/roles/eos.hpp>

namespace cloudfall::plugins {

class IdealGasEos final : public Eos {
 public:
  static ParamSpec describe();
  IdealGasEos(const Params& p, const RunContext& ctx);
  IdealGasEos(double gamma, double mu, const UnitSystem& units);

  void initialise(State& s) override;
  void update(State& s) override;
  double u_of_T(double T, double rho) const override;
  double T_of_u(double u, double rho) const override;
  double mean_molecular_weight(double, double) const override { return mu_; }
  std::vector<TableAxis> tabulate_axes() const override;
  Table tabulate(const std::vector<std::vector<double>>& axes) const override;

  double gamma() const { return gamma_; }

 private:
  double gamma_;
  double mu_;
  double zeta_;  // R0 / mu per kelvin, code units of specific energy
  UnitSystem units_;
};

}  // namespace cloudfall::plugins
