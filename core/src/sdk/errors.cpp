#include "cloudfall/errors.hpp"

namespace cloudfall {

Error::Error(const std::string& what) : std::runtime_error(what) {}
Error::~Error() = default;
ConfigError::ConfigError(const std::string& what) : Error(what) {}
ConfigError::~ConfigError() = default;

}  // namespace cloudfall
