# libcf_ic_random_sphere.so: random uniform sphere, ML91 eq. 8.1 (YAML `initial_conditions: {plugin: random_sphere}`).
cloudfall_add_plugin(cf_ic_random_sphere SOURCES src/random_sphere_ic.cpp src/plugin.cpp)

if(CLOUDFALL_BUILD_TESTS OR NOT DEFINED CLOUDFALL_BUILD_TESTS)
  cloudfall_add_test(test_ic_random_sphere SOURCES tests/test_random_sphere.cpp src/random_sphere_ic.cpp)
  target_include_directories(test_ic_random_sphere PRIVATE src)
endif()
