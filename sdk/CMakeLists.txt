# The public SDK: headers, the CMake package (find_package(cloudfall)) and the plugin helper.
set_target_properties(cloudfall_core PROPERTIES EXPORT_NAME sdk)
install(DIRECTORY include/cloudfall DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

include(CMakePackageConfigHelpers)
set(CLOUDFALL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/cloudfall)
configure_package_config_file(cmake/cloudfallConfig.cmake.in
  "${PROJECT_BINARY_DIR}/cloudfallConfig.cmake" INSTALL_DESTINATION ${CLOUDFALL_CMAKE_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/cloudfallConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(EXPORT cloudfallTargets NAMESPACE cloudfall:: DESTINATION ${CLOUDFALL_CMAKE_DIR})
install(FILES "${PROJECT_BINARY_DIR}/cloudfallConfig.cmake" "${PROJECT_BINARY_DIR}/cloudfallConfigVersion.cmake"
  cmake/CloudfallPlugin.cmake cmake/cloudfall_catch_main.cpp DESTINATION ${CLOUDFALL_CMAKE_DIR})
# The examples third parties start from (share/doc/cloudfall/examples/).
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
