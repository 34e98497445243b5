# The `uniform` heating term (libcf_heating_uniform.so).
cloudfall_add_plugin(cf_heating_uniform SOURCES src/plugin.cpp src/uniform_heating.cpp)

if(CLOUDFALL_BUILD_TESTS)
  cloudfall_add_test(test_heating_uniform SOURCES tests/test_uniform_heating.cpp src/uniform_heating.cpp)
  target_include_directories(test_heating_uniform PRIVATE src ${PROJECT_SOURCE_DIR}/core/include)
  add_dependencies(test_heating_uniform cf_heating_uniform)
endif()
