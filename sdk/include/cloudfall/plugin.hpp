// What a plugin library exports: a plain-data stamp read before any C++ is called, and one
// registration function (through BOOST_DLL_ALIAS) whose symbol carries the ABI number.
//
//   class MyGravity final : public cloudfall::Gravity {
//    public:
//     static cloudfall::ParamSpec describe();
//     MyGravity(const cloudfall::Params&, const cloudfall::RunContext&);
//     ...
//   };
//   CLOUDFALL_PLUGIN(MyGravity, "my_gravity", "1.0.0")
#pragma once

#include <boost/config.hpp>
#include <boost/dll/alias.hpp>
#include <boost/preprocessor/cat.hpp>
#include <cstddef>
#include <cstdint>

#include "cloudfall/module.hpp"
#include "cloudfall/params.hpp"
#include "cloudfall/state.hpp"
#include "cloudfall/version.hpp"

namespace cloudfall {

inline constexpr std::uint32_t plugin_stamp_magic = 0xC10DFA11u;

// Plain data, so that the host can read it whatever the plugin was built with. The first two
// fields keep their place in every ABI, so that a plugin of another ABI is named and refused.
struct PluginStamp {
  std::uint32_t magic;
  std::uint32_t abi;         // CLOUDFALL_SDK_ABI of the SDK the plugin was built against
  std::uint32_t real_size;   // sizeof(double)
  std::uint32_t index_size;  // sizeof(std::size_t)
  std::uint32_t cxx11_abi;   // _GLIBCXX_USE_CXX11_ABI
  std::uint32_t reserved;    // 0
  const char* sdk_version;
  const char* name;          // the YAML name
  const char* version;       // the plugin's own version
  const char* role;          // the role's name (role.hpp), e.g. "gravity"
};

using PluginCreateFn = Module* (*)(const Params&, const RunContext&);
using PluginDescribeFn = ParamSpec (*)();

struct PluginDescriptor {
  const char* name;
  const char* role;  // the role's name
  const char* version;
  PluginDescribeFn describe;  // parameter schema; its description is the plugin's one-liner
  PluginCreateFn create;      // new instance (owned by the host, deleted before the library closes)
};

}  // namespace cloudfall

#define CLOUDFALL_STAMP_SYMBOL cloudfall_plugin_stamp
#define CLOUDFALL_REGISTER_SYMBOL BOOST_PP_CAT(cloudfall_register_abi, CLOUDFALL_SDK_ABI)

#define CLOUDFALL_PLUGIN(Class, Name, Version)                                                      \
  extern "C" BOOST_SYMBOL_EXPORT const ::cloudfall::PluginStamp CLOUDFALL_STAMP_SYMBOL;             \
  extern "C" BOOST_SYMBOL_EXPORT const ::cloudfall::PluginStamp CLOUDFALL_STAMP_SYMBOL = {          \
      ::cloudfall::plugin_stamp_magic,                                                              \
      static_cast<std::uint32_t>(CLOUDFALL_SDK_ABI),                                                \
      static_cast<std::uint32_t>(sizeof(double)),                                                   \
      static_cast<std::uint32_t>(sizeof(std::size_t)),                                              \
      static_cast<std::uint32_t>(_GLIBCXX_USE_CXX11_ABI),                                           \
      0u,                                                                                           \
      CLOUDFALL_SDK_VERSION,                                                                        \
      Name,                                                                                         \
      Version,                                                                                      \
      Class::role};                                                                                 \
  namespace cloudfall_plugin_entry {                                                                \
  static ::cloudfall::Module* create(const ::cloudfall::Params& p, const ::cloudfall::RunContext& c) { \
    return new Class(p, c);                                                                         \
  }                                                                                                 \
  static const ::cloudfall::PluginDescriptor* descriptor() {                                        \
    static const ::cloudfall::PluginDescriptor d{Name, Class::role, Version, &Class::describe,      \
                                                 &create};                                          \
    return &d;                                                                                      \
  }                                                                                                 \
  }                                                                                                 \
  BOOST_DLL_ALIAS(cloudfall_plugin_entry::descriptor, CLOUDFALL_REGISTER_SYMBOL)
