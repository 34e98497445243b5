// Sinks beside the grid (README "Sinks"): point masses whose gravity the grid does not carry. The
// grid solves for the other particles only; each sink is coupled to every one of them, and to the
// other sinks, by direct summation with the cubic-spline softened kernel of `direct` and `tree`
// (sdk/include/cloudfall/softened_gravity.hpp, docs/physics/gravity.md §2), softened by the sink's
// own length: ε = ε_s for a sink–particle pair, ε = ½(ε_s + ε_t) for two sinks (`direct`'s rule).
// Cost O(N × N_sinks).
//
// Momentum. Each sink–particle pair is evaluated once, and its force factor F and separation d feed
// both sides: the particle gets +m_s F d, the sink −m_i F d, so the pair forces are equal and
// opposite up to the rounding of those two products. The sink–sink factors are computed by
// expressions symmetric in the pair (mean_softening_inverses), so bit-identical in both rows.
//
// Determinism: the particles are taken in fixed blocks, each sink's sum is made per block and the
// blocks are added in order, so the result is the same bits at any thread count.
#pragma once

#include <cstddef>
#include <vector>

namespace cloudfall::mg {

struct PointMasses {
  const double *x = nullptr, *y = nullptr, *z = nullptr, *m = nullptr;
  std::size_t n = 0;
};

class SinkCoupling {
 public:
  // Adds the sinks' acceleration and potential to the n grid particles' gx, gy, gz, phi, and writes
  // each sink's (from every grid particle and every other sink) to sgx, sgy, sgz, sphi. eps: the
  // sinks' softening lengths (> 0).
  void compute(const PointMasses& grid, const PointMasses& sinks, const double* eps, double G, double* gx,
               double* gy, double* gz, double* phi, double* sgx, double* sgy, double* sgz, double* sphi);

 private:
  std::vector<double> partial_;  // per block and sink: the block's g_x, g_y, g_z, phi on the sink
};

}  // namespace cloudfall::mg
