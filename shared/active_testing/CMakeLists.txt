# cloudfall_active_testing: for plugins' tests (header only): an ActiveSet of chosen particles
# installed in a State, for individual time steps (active_selection.hpp; uses the core's
# StateControl, as the core does), and an independent brute-force gravity sum with sinks
# (gravity_reference.hpp).
add_library(cloudfall_active_testing INTERFACE)
target_include_directories(cloudfall_active_testing INTERFACE include ${PROJECT_SOURCE_DIR}/core/include)
