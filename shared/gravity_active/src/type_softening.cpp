#include "type_softening.hpp"

#include <cloudfall/errors.hpp>

#include <cmath>
#include <map>
#include <sstream>

namespace cloudfall::gravity_active {

TypeSoftening type_softening(const MassiveParticles& m, std::size_t k0, std::size_t k1, double fallback,
                             const std::string& module, double* eps) {
  TypeSoftening r;
  for (std::size_t k = k0; k < k1; ++k) {
    const double h = m.h[k];
    if (h > 0 && std::isfinite(h)) {
      eps[k - k0] = h;
      r.uniform = r.uniform && h == fallback;
      continue;
    }
    if (h == 0 && fallback > 0) {
      eps[k - k0] = fallback;
      ++r.defaulted;
      continue;
    }
    std::ostringstream msg;
    msg << "gravity " << module << ": a " << particle_type_name(m.type_of(k)) << " particle has softening length h = "
        << h;
    if (h == 0)
      msg << "; with this softening every particle other than gas needs its own h > 0 (or use a fixed softening, "
             "which a particle with h = 0 then takes)";
    else
      msg << "; a softening length must be finite and >= 0";
    throw Error(msg.str());
  }
  return r;
}

std::string defaulted_softening_message(const MassiveParticles& m, std::size_t k0, std::size_t k1,
                                        const std::string& module, const std::string& what) {
  std::map<std::string, std::size_t> count;
  for (std::size_t k = k0; k < k1; ++k)
    if (m.h[k] == 0) ++count[particle_type_name(m.type_of(k))];
  if (count.empty()) return "";
  std::ostringstream msg;
  msg << "gravity " << module << ":";
  const char* sep = " ";
  for (const auto& [type, n] : count) {
    msg << sep << n << " " << type;
    sep = ", ";
  }
  msg << " particles have h = 0 (no softening length of their own): they use " << what;
  return msg.str();
}

}  // namespace cloudfall::gravity_active
