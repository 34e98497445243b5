// The subcommands of the cloudfall executable.
#pragma once

#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace cloudfall::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void print_usage(std::ostream& os);
int cmd_run(const std::vector<std::string>& args);
int cmd_check(const std::vector<std::string>& args);
int cmd_plugins(const std::vector<std::string>& args);
int cmd_describe(const std::vector<std::string>& args);
int cmd_tabulate(const std::vector<std::string>& args);

}  // namespace cloudfall::cli
