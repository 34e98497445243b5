// Library entry point of libcf_ic_maclaurin_disk.so.
#include <cloudfall/plugin.hpp>

#include "maclaurin_disk_ic.hpp"

CLOUDFALL_PLUGIN(cloudfall::plugins::MaclaurinDiskIC, "maclaurin_disk", "1.0.0")
