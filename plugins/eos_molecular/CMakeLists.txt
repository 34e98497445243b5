# libcf_eos_molecular.so: the `molecular` EOS of ML91 sec. 3 (YAML `eos: {plugin: molecular}`).
set(CF_MOLECULAR_PHYSICS src/molecular_eos_physics.cpp src/molecular_table.cpp)

cloudfall_add_plugin(cf_eos_molecular
  SOURCES src/plugin.cpp src/molecular_eos.cpp ${CF_MOLECULAR_PHYSICS}
  LIBRARIES OpenMP::OpenMP_CXX)

if(CLOUDFALL_BUILD_TESTS)
  cloudfall_add_test(test_eos_molecular
    SOURCES tests/test_molecular_eos_physics.cpp tests/test_adiabatic_index.cpp
            tests/test_molecular_table.cpp tests/test_molecular_eos_plugin.cpp
            src/molecular_eos.cpp ${CF_MOLECULAR_PHYSICS}
    LIBRARIES OpenMP::OpenMP_CXX)
  target_include_directories(test_eos_molecular PRIVATE src)
endif()
