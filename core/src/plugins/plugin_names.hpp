// Helpers for plugin-name diagnostics (plugin_names.cpp).
#pragma once

#include <string>

#include "cloudfall_core/plugin_manager.hpp"

namespace cloudfall::core {

// Whether the file's dynamic symbol table has cloudfall_plugin_stamp (read without loading it).
bool exports_plugin_stamp(const std::string& path);
// "<path> registers 'n' in the r role (...), so its file must be named libcf_r_n.so: rename ..."
std::string rename_advice(const PluginInfo& info);

}  // namespace cloudfall::core
