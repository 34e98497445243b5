// The one table of roles (role.hpp), seeded with the built-in roles of roles.hpp.
#include <mutex>

#include "cloudfall/errors.hpp"
#include "cloudfall/roles.hpp"

namespace cloudfall {

namespace {

// Reserved once so that pointers to entries (find_role) stay valid while roles are added.
constexpr std::size_t kMaxRoles = 256;

std::vector<RoleInfo>& table() {
  static std::vector<RoleInfo> t = [] {
    std::vector<RoleInfo> v;
    v.reserve(kMaxRoles);
    for (auto& r : builtin_roles()) v.push_back(std::move(r));
    return v;
  }();
  return t;
}

std::mutex& table_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::Density: return "density";
    case Stage::Eos: return "update";
    case Stage::Forces: return "forces";
    case Stage::Gravity: return "accelerations";
    case Stage::Sources: return "heat";
    case Stage::AfterStep: return "after_step";
    case Stage::Analyse: return "analyse";
  }
  return "?";
}

const std::vector<RoleInfo>& roles() { return table(); }

const RoleInfo* find_role(const std::string& name) {
  for (const auto& r : table())
    if (r.name == name || r.section == name) return &r;
  return nullptr;
}

const RoleInfo& role_info(const std::string& name) {
  if (const RoleInfo* r = find_role(name)) return *r;
  std::string list;
  for (const auto& r : table()) list += (list.empty() ? "" : ", ") + r.name;
  throw Error("unknown role '" + name + "' (roles: " + list + ")");
}

void register_role(const RoleInfo& info) {
  std::lock_guard<std::mutex> lock(table_mutex());
  if (info.name.empty() || info.section.empty() || info.prefix.empty())
    throw Error("register_role: a role needs a name, a section and a library prefix");
  if (!info.is_instance) throw Error("register_role: role '" + info.name + "' has no is_instance test");
  for (const auto& r : table()) {
    if (r.name == info.name || r.section == info.section)
      throw Error("register_role: role '" + info.name + "' is already registered");
    if (r.prefix == info.prefix)
      throw Error("register_role: library prefix '" + info.prefix + "' already belongs to role '" + r.name + "'");
  }
  if (table().size() == kMaxRoles) throw Error("register_role: more than 256 roles");
  table().push_back(info);
}

}  // namespace cloudfall
