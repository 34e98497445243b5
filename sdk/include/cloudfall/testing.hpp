// Test helpers for plugin authors: build a module's Params as the core would for a YAML section,
// every default filled in and the given values marked as given (without the core's validation).
#pragma once

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>

#include "cloudfall/params.hpp"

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
