# The path a third party takes: install cloudfall into a temporary prefix, build the SDK example
# against it with find_package alone, and run a YAML that loads the example by name.
add_test(NAME sdk.example_plugin_out_of_tree
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${PROJECT_BINARY_DIR}/tests/sdk_work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree.cmake)
set_tests_properties(sdk.example_plugin_out_of_tree PROPERTIES LABELS "sdk" TIMEOUT 600 RUN_SERIAL TRUE)
# The project configures with the tests off (no Catch2 functions then).
add_test(NAME sdk.configure_without_tests
  COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR} -B ${PROJECT_BINARY_DIR}/tests/no_tests_build -DCLOUDFALL_BUILD_TESTS=OFF)
set_tests_properties(sdk.configure_without_tests PROPERTIES LABELS "sdk" TIMEOUT 300)
