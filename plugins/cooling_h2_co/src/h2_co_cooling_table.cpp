#include "h2_co_cooling_table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace cloudfall::cooling {
namespace {

// ln f for f > 0; functions that underflow (vibrational terms far below 50 K) are floored at
// ln(1e-300) and read back as exactly 0.
constexpr double log_floor = -690.7755278982137;  // ln(1e-300)
constexpr double log_zero_threshold = log_floor + 1.0;

double safe_log(double f) { return f > 1e-300 ? std::log(f) : log_floor; }

double log_function(double x, int k, const CoolingOptions& options) {
  return safe_log(temperature_function(temperature_functions(std::exp(x), options), k));
}

}  // namespace

CoolingTable::CoolingTable(const CoolingOptions& options, const CoolingTableOptions& table_options)
    : options_(options),
      T_min_(std::max(1.0, std::min(options.T_cutoff, options.T_cutoff_h2))),
      T_max_(table_options.T_max) {
  if (!(T_max_ > T_min_)) throw std::invalid_argument("CoolingTable: T_max must exceed T_min");
  if (table_options.points_per_decade < 2)
    throw std::invalid_argument("CoolingTable: points_per_decade must be >= 2");
  const double x0 = std::log(T_min_), x1 = std::log(T_max_);
  const auto intervals = static_cast<std::size_t>(
      std::ceil(std::log10(T_max_ / T_min_) * table_options.points_per_decade));
  const double h = (x1 - x0) / static_cast<double>(intervals);
  constexpr double d = 1e-4;  // finite-difference step in ln T (4th order: error ~ d^4)
  for (int k = 0; k < temperature_function_count; ++k) {
    std::vector<double> values(intervals + 1), slopes(intervals + 1);
    for (std::size_t i = 0; i <= intervals; ++i) {
      const double x = x0 + h * static_cast<double>(i);
      values[i] = log_function(x, k, options_);
      slopes[i] = (-log_function(x + 2 * d, k, options_) + 8 * log_function(x + d, k, options_) -
                   8 * log_function(x - d, k, options_) + log_function(x - 2 * d, k, options_)) /
                  (12 * d);
    }
    log_functions_[static_cast<std::size_t>(k)] = interpolation::UniformHermite(
        x0, h, std::move(values), std::move(slopes), /*limit_monotone=*/false);
  }
}

TemperatureFunctions CoolingTable::functions(double T) const {
  if (!(T >= T_min_ && T <= T_max_)) return temperature_functions(T, options_);
  const double x = std::log(T);
  TemperatureFunctions f;
  for (int k = 0; k < temperature_function_count; ++k) {
    const double v = log_functions_[static_cast<std::size_t>(k)](x).value;
    temperature_function(f, k) = v > log_zero_threshold ? std::exp(v) : 0.0;
  }
  return f;
}

CoolingRates CoolingTable::rates(double n_tot, double T, double y) const {
  return assemble_rates(n_tot, T, y, functions(T), options_);
}

}  // namespace cloudfall::cooling
