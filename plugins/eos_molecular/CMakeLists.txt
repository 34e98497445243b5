# libcf_eos_molecular.so: the `molecular` EOS of ML91 sec. 3 (YAML `eos: {plugin: molecular}`).
# The physics (eqs. 3.1-3.12, the E(H2) table) is the shared library cloudfall_molecular (shared/molecular/).
cloudfall_add_plugin(cf_eos_molecular
  SOURCES src/plugin.cpp src/molecular_eos.cpp
  LIBRARIES cloudfall_molecular OpenMP::OpenMP_CXX)

if(CLOUDFALL_BUILD_TESTS)
  cloudfall_add_test(test_eos_molecular
    SOURCES tests/test_molecular_eos_plugin.cpp src/molecular_eos.cpp
    LIBRARIES cloudfall_molecular OpenMP::OpenMP_CXX)
  target_include_directories(test_eos_molecular PRIVATE src)
endif()
