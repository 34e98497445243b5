// Exceptions shared by the host and plugins. Exported with out-of-line destructors so that
// `catch` works across library boundaries.
#pragma once

#include <stdexcept>
#include <string>

#include "cloudfall/export.hpp"

namespace cloudfall {

// Any error a user can fix: a bad configuration value, a missing file, an unknown plugin.
class CLOUDFALL_API Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what);
  ~Error() override;
};

// A configuration error; the message starts with "file:line:column: section.key:" where known.
class CLOUDFALL_API ConfigError : public Error {
 public:
  explicit ConfigError(const std::string& what);
  ~ConfigError() override;
};

}  // namespace cloudfall
