# cloudfall_active_testing: for plugins' tests of individual time steps, an ActiveSet of chosen
# particles installed in a State (header only; uses the core's StateControl, as the core does).
add_library(cloudfall_active_testing INTERFACE)
target_include_directories(cloudfall_active_testing INTERFACE include ${PROJECT_SOURCE_DIR}/core/include)
