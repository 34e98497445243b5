# The `ideal_gas` equation of state (libcf_eos_ideal_gas.so).
cloudfall_add_plugin(cf_eos_ideal_gas
  SOURCES src/plugin.cpp src/ideal_gas_eos.cpp
  LIBRARIES OpenMP::OpenMP_CXX)

if(CLOUDFALL_BUILD_TESTS)
  cloudfall_add_test(test_eos_ideal_gas SOURCES tests/test_ideal_gas_eos.cpp src/ideal_gas_eos.cpp
    LIBRARIES OpenMP::OpenMP_CXX cloudfall_active_testing)
  target_include_directories(test_eos_ideal_gas PRIVATE src)
endif()
