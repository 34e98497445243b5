// What `cloudfall describe` prints for a parameter spec: the parameter table and a YAML template
// that validates as it stands (tests/unit/test_describe_templates.cpp feeds every shipped
// plugin's template back through the validator).
#pragma once

#include <ostream>
#include <string>

#include "cloudfall/export.hpp"
#include "cloudfall/params.hpp"

namespace cloudfall::core {

// "  name  type, default D unit\n    doc\n    allowed: ...\n" for every parameter.
CLOUDFALL_API void print_parameters(std::ostream& os, const ParamSpec& spec);
// "section:\n  plugin: NAME\n  key: default unit    # doc\n"; keys without a default are commented out.
CLOUDFALL_API std::string yaml_template(const ParamSpec& spec, const std::string& section);

}  // namespace cloudfall::core
