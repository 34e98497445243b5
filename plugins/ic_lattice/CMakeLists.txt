# libcf_ic_lattice.so: cubic or bcc lattice filling a box (YAML `initial_conditions: {plugin: lattice}`).
set(_lattice_sources src/box_lattice.cpp src/periodic_domain.cpp src/lattice_ic.cpp)
cloudfall_add_plugin(cf_ic_lattice SOURCES ${_lattice_sources} src/plugin.cpp)

if(CLOUDFALL_BUILD_TESTS OR NOT DEFINED CLOUDFALL_BUILD_TESTS)
  cloudfall_add_test(test_ic_lattice SOURCES tests/test_lattice.cpp ${_lattice_sources})
  target_include_directories(test_ic_lattice PRIVATE src)
endif()
