# libcf_ic_maclaurin_disk.so: Maclaurin disk, ML91 eqs. 8.2-8.4 (YAML `initial_conditions: {plugin: maclaurin_disk}`).
cloudfall_add_plugin(cf_ic_maclaurin_disk SOURCES src/maclaurin_disk_ic.cpp src/plugin.cpp)

if(CLOUDFALL_BUILD_TESTS OR NOT DEFINED CLOUDFALL_BUILD_TESTS)
  cloudfall_add_test(test_ic_maclaurin_disk SOURCES tests/test_maclaurin_disk.cpp src/maclaurin_disk_ic.cpp)
  target_include_directories(test_ic_maclaurin_disk PRIVATE src)
endif()
