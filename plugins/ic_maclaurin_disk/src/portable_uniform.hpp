// Uniform deviates in the open interval (0, 1) from std::mt19937_64, bit-identical on every platform.
// (std::uniform_real_distribution's algorithm is implementation-defined; mt19937_64's output is not.)
#pragma once

#include <random>

namespace cloudfall::ic {

// The top 53 bits of one 64-bit draw, centred in their interval: (k + ½) 2⁻⁵³, k in [0, 2⁵³), so never
// exactly 0 or 1 (ML91 §8 takes 0 < q < 1; q = 0 would put a particle at r = 0 with undefined angles).
inline double uniform_open01(std::mt19937_64& gen) {
  return (static_cast<double>(gen() >> 11) + 0.5) * 0x1.0p-53;
}

}  // namespace cloudfall::ic
