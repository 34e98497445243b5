# libcf_ic_sphere.so: uniform sphere on a bcc lattice (YAML `initial_conditions: {plugin: sphere}`).
cloudfall_add_plugin(cf_ic_sphere SOURCES src/bcc_ball.cpp src/sphere_ic.cpp src/plugin.cpp)

if(CLOUDFALL_BUILD_TESTS OR NOT DEFINED CLOUDFALL_BUILD_TESTS)
  cloudfall_add_test(test_ic_sphere SOURCES tests/test_sphere.cpp src/bcc_ball.cpp src/sphere_ic.cpp)
  target_include_directories(test_ic_sphere PRIVATE src)
endif()
