// `cloudfall describe`: a spec as a parameter table and a YAML template.
#include "cloudfall_core/spec_text.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace cloudfall::core {

namespace {

// The unit written after a value in the template: none for plain numbers.
std::string template_unit(const ParamDef& d) {
  return d.unit.empty() || d.unit == "1" || d.unit == "code" ? std::string() : " " + d.unit;
}

}  // namespace

void print_parameters(std::ostream& os, const ParamSpec& spec) {
  std::size_t w = 4;
  for (const auto& d : spec.params()) w = std::max(w, d.name.size());
  for (const auto& d : spec.params()) {
    std::string def = d.default_value ? format_value(*d.default_value) : (d.required ? "(required)" : "(unset)");
    os << "  " << std::left << std::setw(int(w)) << d.name << "  " << to_string(d.type) << ", default " << def
       << (d.unit.empty() || d.unit == "1" ? "" : " " + d.unit) << "\n"
       << "  " << std::string(w, ' ') << "  " << d.doc << "\n"
       << "  " << std::string(w, ' ') << "  allowed: " << d.allowed()
       << (d.fallback.empty() ? "" : "; falls back to " + d.fallback) << "\n";
  }
}

std::string yaml_template(const ParamSpec& spec, const std::string& section) {
  std::ostringstream os;
  os << section << ":\n  plugin: " << spec.name << "\n";
  for (const auto& d : spec.params()) {
    const std::string def = d.default_value ? format_value(*d.default_value) : "";
    // A list or vector with a unit cannot carry the unit word: its default is in the declared unit.
    const bool scalar = d.type == ParamType::Real || d.type == ParamType::Integer;
    os << "  " << (d.default_value || d.required ? "" : "# ") << d.name << ": " << def
       << (def.empty() || !scalar ? "" : template_unit(d)) << "    # " << (d.required ? "required: " : "")
       << d.doc << "\n";
  }
  return os.str();
}

}  // namespace cloudfall::core
