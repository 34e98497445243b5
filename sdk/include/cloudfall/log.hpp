// Messages from modules and the core: to the terminal and to the run's log file (run.log).
// A small abstract class with std::string messages, so that the SDK ABI does not depend on the
// logging library behind it (the host uses spdlog; no spdlog or fmt type appears in the SDK).
#pragma once

#include <string>

#include "cloudfall/export.hpp"

namespace cloudfall {

class CLOUDFALL_API Log {
 public:
  virtual ~Log();
  // A line for the user: the terminal's standard output and run.log.
  virtual void info(const std::string& message) = 0;
  // Something the user should look at: standard error and run.log, prefixed "warning: ".
  virtual void warn(const std::string& message) = 0;
  // Detail for whoever debugs a run: run.log only (and the terminal when CLOUDFALL_LOG=debug).
  virtual void debug(const std::string& message) { (void)message; }
};

}  // namespace cloudfall
