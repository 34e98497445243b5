// An EOS for the cooling tests, created by name through the plugin manager as in a run (the
// cooling plugin never compiles another plugin's sources): `molecular`, `isothermal`, `ideal_gas`.
#pragma once

#include <cloudfall/roles/eos.hpp>
#include <cloudfall/testing.hpp>

#include <initializer_list>
#include <string>
#include <utility>

#include "cloudfall_core/plugin_manager.hpp"

namespace cooling_test {

struct EosByName {
  explicit EosByName(const std::string& name,
                     std::initializer_list<std::pair<std::string, cloudfall::ParamValue>> given = {})
      : plugins(cloudfall::core::PluginManager::search_path({}, {})),
        eos(plugins.create<cloudfall::Eos>(
            name, cloudfall::testing::resolve_params(plugins.describe("eos", name), given),
            cloudfall::testing::cloud_context())) {}
  cloudfall::core::PluginManager plugins;  // declared first: outlives the module
  cloudfall::core::ModuleHandle<cloudfall::Eos> eos;
};

}  // namespace cooling_test
