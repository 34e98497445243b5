// SDK version and ABI number. A plugin built against one ABI is refused by a host of another.
#pragma once

#ifndef CLOUDFALL_SDK_ABI
#define CLOUDFALL_SDK_ABI 6
#endif
#define CLOUDFALL_SDK_VERSION "0.6.0"

namespace cloudfall {
inline constexpr int sdk_abi = CLOUDFALL_SDK_ABI;
inline constexpr const char* sdk_version = CLOUDFALL_SDK_VERSION;
}  // namespace cloudfall
