# The `bbp95` sink particles (libcf_sinks_bbp95.so).
cloudfall_add_plugin(cf_sinks_bbp95
  SOURCES src/plugin.cpp src/bbp95_sinks.cpp src/gas_rows.cpp src/sink_physics.cpp
  LIBRARIES OpenMP::OpenMP_CXX)

if(CLOUDFALL_BUILD_TESTS)
  cloudfall_add_test(test_sinks_bbp95 SOURCES tests/test_sinks_bbp95.cpp src/bbp95_sinks.cpp src/gas_rows.cpp src/sink_physics.cpp
                     LIBRARIES OpenMP::OpenMP_CXX)
  target_include_directories(test_sinks_bbp95 PRIVATE src ${PROJECT_SOURCE_DIR}/core/include)
endif()
