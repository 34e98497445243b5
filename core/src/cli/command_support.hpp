// Helpers shared by the subcommands: a plugin found by name in any role, --set parsing.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "cloudfall/module.hpp"
#include "cloudfall_core/config.hpp"
#include "cloudfall_core/plugin_manager.hpp"

namespace cloudfall::cli {

// The role (its name) whose library file (libcf_<prefix>_NAME.so) is on the path, and the plugin; throws
// Error naming the nearest plugin and every plugin found otherwise.
std::pair<std::string, core::PluginInfo> find_any_role(core::PluginManager& pm, const std::string& name);

// --set values; a malformed one is a UsageError.
std::vector<core::Override> parse_overrides(const std::vector<std::string>& sets);

}  // namespace cloudfall::cli
