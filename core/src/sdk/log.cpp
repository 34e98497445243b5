#include "cloudfall/log.hpp"

namespace cloudfall {

Log::~Log() = default;

}  // namespace cloudfall
