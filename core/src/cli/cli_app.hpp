// The command line of cloudfall (CLI11): subcommands, their options, help and version.
#pragma once

#include <string>
#include <vector>

namespace cloudfall::cli {

// Parses `args` (without the program name) and runs the subcommand; returns the exit code
// (0 success, 2 a command-line mistake). Errors of the run itself propagate as exceptions.
int run_command_line(std::vector<std::string> args);

}  // namespace cloudfall::cli
