// Direct summation of the softened self-gravity of N particles (docs/physics/gravity.md §2), O(N²), OpenMP over i.
#pragma once

#include <cstddef>
#include <vector>

namespace cloudfall::direct_gravity {

enum class SofteningMode {
  Fixed,           // one ε for every pair
  SmoothingLength  // ε_ij = ½(ε_i + ε_j), ε_i = factor × h_i
};

// Sources and field points are the same N particles (structure of arrays).
struct DirectSumInput {
  const double* x = nullptr;
  const double* y = nullptr;
  const double* z = nullptr;
  const double* m = nullptr;
  const double* eps = nullptr;  // per-particle ε_i (SmoothingLength mode only)
  std::size_t n = 0;
  SofteningMode mode = SofteningMode::Fixed;
  double eps_fixed = 0;         // Fixed mode
  double G = 1;
};

// Overwrites gx, gy, gz with the gravitational acceleration and phi with the specific potential (the
// particle's own term excluded). Each output has n entries. Uses the threads of the enclosing OpenMP setting.
void direct_sum(const DirectSumInput& in, double* gx, double* gy, double* gz, double* phi);

}  // namespace cloudfall::direct_gravity
