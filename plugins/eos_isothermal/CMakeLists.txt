# The `isothermal` equation of state (libcf_eos_isothermal.so).
cloudfall_add_plugin(cf_eos_isothermal
  SOURCES src/plugin.cpp src/isothermal_eos.cpp
  LIBRARIES OpenMP::OpenMP_CXX)

if(CLOUDFALL_BUILD_TESTS)
  cloudfall_add_test(test_eos_isothermal SOURCES tests/test_isothermal_eos.cpp src/isothermal_eos.cpp LIBRARIES OpenMP::OpenMP_CXX)
  target_include_directories(test_eos_isothermal PRIVATE src)
endif()
