// One number through a printf format, for the run loop's messages and progress lines.
#pragma once

#include <cstdio>
#include <string>

namespace cloudfall::core {

inline std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace cloudfall::core
