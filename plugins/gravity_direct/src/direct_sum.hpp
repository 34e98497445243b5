// Direct summation of the softened self-gravity of N particles (docs/physics/gravity.md §2), O(N²), OpenMP over i.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace cloudfall::direct_gravity {

enum class SofteningMode {
  Fixed,           // one ε for every pair
  SmoothingLength  // ε_ij = ½(ε_i + ε_j), ε_i = factor × h_i
};
// In direct_sum, SmoothingLength means "a length per particle, ε_ij = ½(ε_i + ε_j)": the plugin also
// uses it in its fixed mode when other particle types (sinks) bring their own softening lengths.

// The sources are N particles (structure of arrays); the field points are the same particles, or
// the subset rows[0..n_rows) of them (individual time steps: the active ones).
struct DirectSumInput {
  const double* x = nullptr;
  const double* y = nullptr;
  const double* z = nullptr;
  const double* m = nullptr;
  const double* eps = nullptr;  // per-particle ε_i (SmoothingLength only)
  std::size_t n = 0;
  SofteningMode mode = SofteningMode::Fixed;
  double eps_fixed = 0;         // Fixed mode
  double G = 1;
  const std::uint32_t* rows = nullptr;  // field points (ascending indices), or null for all n
  std::size_t n_rows = 0;
};

// Overwrites gx, gy, gz with the gravitational acceleration and phi with the specific potential (the
// particle's own term excluded) of each field point; each output has n entries, of which only the
// field points' are written. A field point's result does not depend on which others are computed.
// Uses the threads of the enclosing OpenMP setting.
void direct_sum(const DirectSumInput& in, double* gx, double* gy, double* gz, double* phi);

}  // namespace cloudfall::direct_gravity
