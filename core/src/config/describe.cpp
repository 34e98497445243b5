// `cloudfall describe NAME`: a plugin's parameters and a YAML template.
#include <algorithm>
#include <iomanip>
#include <ostream>

#include "cloudfall/role.hpp"
#include "cloudfall_core/config.hpp"

namespace cloudfall::core {

void describe_plugin(std::ostream& os, const ParamSpec& spec, const std::string& role) {
  const RoleInfo* info = find_role(role);
  const std::string section = info ? info->section : role;
  os << spec.name << " (" << role << "): " << spec.description << "\n\nparameters:\n";
  std::size_t w = 4;
  for (const auto& d : spec.params()) w = std::max(w, d.name.size());
  for (const auto& d : spec.params()) {
    std::string def = d.default_value ? format_value(*d.default_value) : (d.required ? "(required)" : "(unset)");
    os << "  " << std::left << std::setw(int(w)) << d.name << "  " << to_string(d.type) << ", default " << def
       << (d.unit.empty() || d.unit == "1" ? "" : " " + d.unit) << "\n"
       << "  " << std::string(w, ' ') << "  " << d.doc << "\n"
       << "  " << std::string(w, ' ') << "  allowed: " << d.allowed()
       << (d.fallback.empty() ? "" : "; defaults to " + d.fallback + " when that module is present" +
                                         (d.fallback_mismatch == FallbackMismatch::accept ? ""
                                          : d.fallback_mismatch == FallbackMismatch::warn
                                              ? " (a different value given: a warning)"
                                              : " (a different value given: an error)"))
       << "\n";
  }
  if (!spec.rules().empty()) {
    os << "\nrules:\n";
    for (const auto& r : spec.rules()) os << "  " << r.describe() << "\n";
  }
  os << "\nYAML template:\n" << section << ":\n  plugin: " << spec.name << "\n";
  for (const auto& d : spec.params()) {
    std::string def = d.default_value ? format_value(*d.default_value) : "";
    os << "  " << (d.default_value || d.required ? "" : "# ") << d.name << ": " << def
       << (d.unit.empty() || d.unit == "1" || d.unit == "code" || def.empty() ? "" : " " + d.unit)
       << "    # " << d.doc << "\n";
  }
}

}  // namespace cloudfall::core
