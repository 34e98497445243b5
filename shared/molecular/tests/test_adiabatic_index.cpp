// The sound-speed index Gamma_1 = (d ln P / d ln rho)_s against a numerical adiabat.
#include <catch2/catch.hpp>

#include <cmath>

#include "molecular_constants.hpp"
#include "molecular_eos_physics.hpp"
#include "molecular_table.hpp"

using namespace cloudfall::molecular;
namespace c = cloudfall::molecular::constants;

namespace {

// Integrate du/d ln rho = P/rho (first law with ds = 0) with RK4 from (T0, rho0) to
// rho0 e^{s}, returning ln P there; T(u, rho) from the table inversion.
double log_pressure_on_adiabat(const MolecularTable& t, double T0, double rho0, double s) {
  const int steps = 16;
  const double h = s / steps;
  double u = t.u(T0, rho0), lr = std::log(rho0), T = T0;
  auto rhs = [&](double lr_, double u_) {
    const double rho = std::exp(lr_);
    T = t.T_of_u(u_, rho, T);
    return t.state(T, rho).P / rho;
  };
  for (int i = 0; i < steps; ++i) {
    const double k1 = rhs(lr, u), k2 = rhs(lr + 0.5 * h, u + 0.5 * h * k1),
                 k3 = rhs(lr + 0.5 * h, u + 0.5 * h * k2), k4 = rhs(lr + h, u + h * k3);
    u += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    lr += h;
  }
  const double rho = std::exp(lr);
  return std::log(t.state(t.T_of_u(u, rho, T), rho).P);
}

}  // namespace

TEST_CASE("Gamma_1 equals d ln P / d ln rho along a numerical adiabat", "[eos]") {
  const MolecularGasParams gas{};
  const MolecularTable table(gas, {});
  // Central difference over +-1e-3 in ln rho: truncation ~ 1e-6 Gamma'''; the table is
  // self-consistent (u, P and Gamma_1 from the same E(H2) interpolant), so 1e-5 is a real test
  // that would catch a missing dissociation term (which changes Gamma_1 by up to 0.4).
  const double s = 1e-3;
  struct Case { double T, rho; };
  for (const Case& k : {Case{10.0, 1e-22}, Case{50.0, 1e-22}, Case{70.0, 8.077e-23},
                        Case{1000.0, 100 * c::m_hydrogen / 0.75}, Case{1300.0, 1e-18},
                        Case{1500.0, 1e-16}, Case{3000.0, 1e-22}}) {
    INFO("T = " << k.T << " K, rho = " << k.rho);
    const double numerical = (log_pressure_on_adiabat(table, k.T, k.rho, s) -
                              log_pressure_on_adiabat(table, k.T, k.rho, -s)) / (2 * s);
    CHECK(table.state(k.T, k.rho).gamma == Approx(numerical).epsilon(1e-5));
    CHECK(adiabatic_index(k.T, k.rho, gas) == Approx(numerical).epsilon(1e-5));
  }
  // limits: 5/3 for cold (rotation frozen) and for fully atomic gas
  CHECK(adiabatic_index(5.0, 1e-22, gas) == Approx(5.0 / 3.0).epsilon(1e-6));
  CHECK(adiabatic_index(3000.0, 1e-22, gas) == Approx(5.0 / 3.0).epsilon(1e-3));
}
