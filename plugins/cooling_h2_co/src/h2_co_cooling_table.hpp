// The subsidiary functions of T of the H2/CO cooling, tabulated once at start-up on a uniform
// ln T grid and interpolated (ML91 sec. 4: "we therefore constructed tables of the subsidiary
// functions of T and used interpolation to save time").
//
// Each function f_k(T) > 0 is stored as ln f_k against ln T, as a cubic Hermite with node slopes
// from a fourth-order finite difference of the direct formula; the density-dependent assembly
// (eq. 4.1, cut-offs, heating) is the same code as the direct evaluation. Outside the table the
// direct formulas are used, so the table never changes a result by more than its interpolation
// error (measured <= 4e-6 of Lambda at the default 50 points per decade).
#pragma once

#include <array>

#include "h2_co_cooling_physics.hpp"
#include "uniform_hermite.hpp"

namespace cloudfall::cooling {

struct CoolingTableOptions {
  double T_max = 1.0e5;         // K; the table starts at min(T_cutoff, T_cutoff_h2), >= 1 K
  int points_per_decade = 50;   // accuracy parameter
};

class CoolingTable {
public:
  CoolingTable(const CoolingOptions& options, const CoolingTableOptions& table_options);

  const CoolingOptions& options() const { return options_; }
  double T_min() const { return T_min_; }
  double T_max() const { return T_max_; }

  TemperatureFunctions functions(double T) const;  // interpolated (direct outside the table)
  CoolingRates rates(double n_tot, double T, double y) const;  // eq. 4.1 from the table

private:
  CoolingOptions options_;
  double T_min_, T_max_;
  std::array<interpolation::UniformHermite, temperature_function_count> log_functions_;
};

}  // namespace cloudfall::cooling
