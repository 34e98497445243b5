// cloudfall: the command-line interface (issue 2 "CLI").
#include <iostream>
#include <string>
#include <vector>

#include "cloudfall/errors.hpp"
#include "cloudfall/version.hpp"
#include "commands.hpp"

using namespace cloudfall;

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      cli::print_usage(std::cout);
      return args.empty() ? 2 : 0;
    }
    if (args[0] == "--version") {
      std::cout << "cloudfall " << CLOUDFALL_VERSION << " (SDK " << sdk_version << ", ABI " << sdk_abi << ")\n";
      return 0;
    }
    const std::string cmd = args[0];
    args.erase(args.begin());
    if (cmd == "run") return cli::cmd_run(args);
    if (cmd == "check") return cli::cmd_check(args);
    if (cmd == "plugins") return cli::cmd_plugins(args);
    if (cmd == "describe") return cli::cmd_describe(args);
    if (cmd == "tabulate") return cli::cmd_tabulate(args);
    std::cerr << "cloudfall: unknown command '" << cmd << "' (commands: run, check, plugins, describe, tabulate; "
              << "see cloudfall --help)\n";
    return 2;
  } catch (const cli::UsageError& e) {
    std::cerr << "cloudfall: " << e.what() << "\n";
    return 2;
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 3;
  }
}
