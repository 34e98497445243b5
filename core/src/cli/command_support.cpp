#include "command_support.hpp"

#include <filesystem>

#include "cloudfall/errors.hpp"
#include "cloudfall/role.hpp"
#include "commands.hpp"

namespace cloudfall::cli {

using core::PluginManager;

// The one place the CLI walks the roles (the role registry, role.hpp): the role whose library
// file (libcf_<prefix>_NAME.so) is on the path.
std::pair<std::string, core::PluginInfo> find_any_role(PluginManager& pm, const std::string& name) {
  for (const RoleInfo& r : roles()) {
    std::error_code ec;
    for (const auto& d : pm.dirs())
      if (std::filesystem::exists(std::filesystem::path(d) / PluginManager::library_file(r.name, name), ec))
        return {r.name, pm.find(r.name, name)};
  }
  const auto all = pm.list_all();
  for (const auto& p : all)  // a library that registers `name` under another file name:
    if (p.name == name) pm.find(p.role, name);  // throws the one error that says how to rename it
  std::vector<std::string> names;
  std::string list;
  for (const auto& p : all) {
    names.push_back(p.name);
    list += (list.empty() ? "" : ", ") + p.name;
  }
  const std::string near = core::nearest_word(name, names);
  throw Error("no plugin named '" + name + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?") +
              " (found: " + list + ")");
}

std::vector<core::Override> parse_overrides(const std::vector<std::string>& sets) {
  std::vector<core::Override> out;
  for (const auto& s : sets) {
    try {
      out.push_back(core::parse_override(s));
    } catch (const ConfigError& e) {
      throw UsageError(e.what());
    }
  }
  return out;
}

}  // namespace cloudfall::cli
