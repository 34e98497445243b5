// Plugin name -> shared library on a search path; stamp check; registry of descriptors; module
// instances that never outlive their library (docs/architecture.md "Plugins").
#pragma once

#include "cloudfall/export.hpp"

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cloudfall/module.hpp"
#include "cloudfall/params.hpp"
#include "cloudfall/plugin.hpp"

namespace boost::dll {
class shared_library;
}

namespace cloudfall::core {

struct CLOUDFALL_API PluginInfo {
  std::string name;
  std::string role;  // the role's name (role.hpp)
  std::string version;
  std::string sdk_version;
  std::string description;
  std::string path;  // the library file
  const PluginDescriptor* descriptor = nullptr;
};

// A module and the library it came from; the library is released after the module.
template <class R>
class CLOUDFALL_API ModuleHandle {
 public:
  ModuleHandle() = default;
  ModuleHandle(std::shared_ptr<boost::dll::shared_library> lib, std::unique_ptr<R> obj, std::string name)
      : lib_(std::move(lib)), obj_(std::move(obj)), name_(std::move(name)) {}
  ModuleHandle(ModuleHandle&&) noexcept = default;
  ModuleHandle& operator=(ModuleHandle&& o) noexcept {
    obj_.reset();  // the old module dies before its library can go
    obj_ = std::move(o.obj_);
    lib_ = std::move(o.lib_);
    name_ = std::move(o.name_);
    return *this;
  }
  ~ModuleHandle() { obj_.reset(); }
  R* operator->() const { return obj_.get(); }
  R& operator*() const { return *obj_; }
  R* get() const { return obj_.get(); }
  explicit operator bool() const { return obj_ != nullptr; }
  const std::string& name() const { return name_; }

 private:
  std::shared_ptr<boost::dll::shared_library> lib_;  // declared first: destroyed last
  std::unique_ptr<R> obj_;
  std::string name_;
};

class CLOUDFALL_API PluginManager {
 public:
  // `dirs`: searched in order, first match wins.
  explicit PluginManager(std::vector<std::string> dirs);
  ~PluginManager();

  // --plugin-path, the YAML's plugin_path, CLOUDFALL_PLUGIN_PATH, then the build or install tree
  // found from the executable's own location.
  static std::vector<std::string> search_path(const std::vector<std::string>& cli_dirs,
                                              const std::vector<std::string>& yaml_dirs);
  static std::string library_file(const std::string& role, const std::string& name);  // "libcf_gravity_direct.so"

  const std::vector<std::string>& dirs() const { return dirs_; }

  // Loads (once) and returns the plugin, or throws Error: unknown name (with the plugins of that
  // role found and the folders searched), ABI mismatch (both versions), wrong role.
  const PluginInfo& find(const std::string& role, const std::string& name, const SourceLocation& where = {});
  ParamSpec describe(const std::string& role, const std::string& name, const SourceLocation& where = {});
  // Every plugin found on the path (each library loaded to read its stamp).
  std::vector<PluginInfo> list_all();
  // Warnings collected while scanning (the same name in two folders, unreadable libraries).
  const std::vector<std::string>& warnings() const { return warnings_; }

  // A new module of that role (checked against the role's class).
  ModuleHandle<Module> create_module(const std::string& role, const std::string& name, const Params& params,
                                     const RunContext& ctx, const SourceLocation& where = {});
  template <class R>
  ModuleHandle<R> create(const std::string& name, const Params& params, const RunContext& ctx,
                         const SourceLocation& where = {}) {
    auto [lib, module] = instantiate(R::role, name, params, ctx, where);
    R* typed = dynamic_cast<R*>(module);
    if (!typed) {
      delete module;
      throw Error("plugin '" + name + "' does not implement the " + std::string(R::role) + " role");
    }
    return ModuleHandle<R>(std::move(lib), std::unique_ptr<R>(typed), name);
  }

 private:
  struct Loaded {
    std::shared_ptr<boost::dll::shared_library> lib;
    PluginInfo info;
  };
  std::pair<std::shared_ptr<boost::dll::shared_library>, Module*> instantiate(const std::string& role,
                                                                              const std::string& name,
                                                                              const Params& params,
                                                                              const RunContext& ctx,
                                                                              const SourceLocation& where);
  Loaded load(const std::string& path);
  std::vector<std::string> names_of_role(const std::string& role);

  std::vector<std::string> dirs_;
  std::map<std::string, Loaded> loaded_;  // by library path
  std::vector<std::string> warnings_;
};

}  // namespace cloudfall::core
