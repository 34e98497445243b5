// Symbol visibility for the SDK classes exported from the core library.
#pragma once

#define CLOUDFALL_API __attribute__((visibility("default")))
