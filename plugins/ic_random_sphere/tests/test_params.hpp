// Resolve a module's parameters the way the core does for a YAML section: every default filled in, the
// given values marked as given. (Test helper; the real resolution, with validation, is the core's.)
#pragma once

#include <cloudfall/params.hpp>

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>

namespace cloudfall::testing {

inline Params resolve_params(const ParamSpec& spec,
                             std::initializer_list<std::pair<std::string, ParamValue>> given = {}) {
  Params p(spec.name);
  for (const ParamDef& d : spec.params())
    if (d.default_value) p.set(d.name, *d.default_value, SourceLocation{}, false);
  for (const auto& [key, value] : given) {
    if (!spec.find(key)) throw std::logic_error("test sets unknown key " + key);
    p.set(key, value, SourceLocation{}, true);
  }
  return p;
}

}  // namespace cloudfall::testing
