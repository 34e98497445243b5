// MolecularTable: accuracy against the direct eq. 3.1, the T(u, rho) round trip, clamping.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "molecular_eos_physics.hpp"
#include "molecular_table.hpp"

using namespace cloudfall::molecular;

namespace {
const MolecularGasParams gas{};
}

TEST_CASE("T(u(T), rho) = T to 1e-6 over 3 K - 1e4 K, rho = 1e-25 ... 1e-14", "[table]") {
  // The requirement, with the default accuracy and the *direct* u of eq. 3.1 (so the
  // interpolation error of the table is included). Measured worst case ~1.3e-8.
  const MolecularTable table(gas, {});
  double worst = 0.0, worst_table_u = 0.0;
  for (double lr = -25.0; lr <= -14.0; lr += 0.25) {
    const double rho = std::pow(10.0, lr);
    for (double lT = std::log10(3.0); lT <= 4.0; lT += 1.3e-3) {
      const double T = std::pow(10.0, lT);
      const double u = u_of_T(T, rho, gas);
      worst = std::max(worst, std::abs(table.T_of_u(u, rho) / T - 1.0));
      worst = std::max(worst, std::abs(table.T_of_u(u, rho, 1.37 * T) / T - 1.0));  // with a guess
      worst_table_u = std::max(worst_table_u, std::abs(table.u(T, rho) / u - 1.0));
    }
  }
  INFO("worst T round trip " << worst << ", worst table u " << worst_table_u);
  CHECK(worst < 1e-6);
  CHECK(worst_table_u < 1e-7);
  CHECK(table.out_of_range_count() == 0);
}

TEST_CASE("table state agrees with the direct functions", "[table]") {
  const MolecularTable table(gas, {});
  for (double rho : {1e-24, 1e-20, 1e-15}) {
    for (double T : {4.0, 33.0, 70.0, 640.0, 1100.0, 2500.0, 9000.0}) {
      const auto s = table.state(T, rho);
      CHECK(s.P == Approx(pressure(T, rho, gas)).epsilon(1e-12));
      CHECK(s.mu == Approx(mean_molecular_weight(dissociation_fraction(T, rho, gas), gas)).epsilon(1e-14));
      CHECK(s.gamma == Approx(adiabatic_index(T, rho, gas)).epsilon(1e-6));
      CHECK(s.c_s == Approx(std::sqrt(s.gamma * s.P / rho)).epsilon(1e-14));
      CHECK(table.du_dT(T, rho) == Approx(du_dT(T, rho, gas)).epsilon(1e-5));
    }
  }
}

TEST_CASE("coarser tables are less accurate (the accuracy parameter works)", "[table]") {
  auto worst_for = [](int points_per_decade) {
    MolecularTableOptions o;
    o.points_per_decade = points_per_decade;
    const MolecularTable t(gas, o);
    double worst = 0.0;
    for (double lT = 0.5; lT <= 4.0; lT += 1e-3) {
      const double T = std::pow(10.0, lT);
      worst = std::max(worst, std::abs(t.u(T, 1e-20) / u_of_T(T, 1e-20, gas) - 1.0));
    }
    return worst;
  };
  const double e10 = worst_for(10), e100 = worst_for(100);
  CHECK(e10 > 100.0 * e100);  // cubic Hermite: error ~ h^4, ratio ~1e4 expected
}

TEST_CASE("out-of-table states are clamped and counted, never NaN", "[table]") {
  MolecularTable table(gas, {});
  const double rho = 1e-22;
  CHECK(table.T_of_u(table.u(table.T_max(), rho) * 10.0, rho) == table.T_max());
  CHECK(table.T_of_u(table.u(table.T_min(), rho) * 0.1, rho) == table.T_min());
  CHECK(table.T_of_u(-5.0, rho) == table.T_min());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(std::isfinite(table.T_of_u(nan, rho)));
  CHECK(std::isfinite(table.T_of_u(1e10, 0.0)));
  CHECK(std::isfinite(table.T_of_u(std::numeric_limits<double>::infinity(), rho)));
  CHECK(table.out_of_range_count() == 6);
  table.reset_out_of_range_count();
  CHECK(table.out_of_range_count() == 0);
  // exactly on an edge is not out of range
  CHECK(table.T_of_u(table.u(table.T_max(), rho), rho) == table.T_max());
  CHECK(table.out_of_range_count() == 0);
}
