# The `barotropic` equation of state (libcf_eos_barotropic.so).
cloudfall_add_plugin(cf_eos_barotropic
  SOURCES src/plugin.cpp src/barotropic_eos.cpp
  LIBRARIES OpenMP::OpenMP_CXX)

if(CLOUDFALL_BUILD_TESTS)
  cloudfall_add_test(test_eos_barotropic SOURCES tests/test_barotropic_eos.cpp src/barotropic_eos.cpp LIBRARIES OpenMP::OpenMP_CXX)
  target_include_directories(test_eos_barotropic PRIVATE src ${PROJECT_SOURCE_DIR}/core/include)
endif()
