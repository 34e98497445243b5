# cloudfall_add_plugin(<target> SOURCES <src>... [LIBRARIES <lib>...] [OUTPUT_DIRECTORY dir] [NO_INSTALL])
# Builds a cloudfall plugin: a shared library named lib<target>.so (by convention
# libcf_<role>_<name>.so) linked against the SDK, with hidden visibility and no undefined symbols.
# In the cloudfall tree it lands in the build's lib/cloudfall/plugins/ and is installed beside the
# host's own plugins; out of tree it lands in the project's build folder.
function(cloudfall_add_plugin target)
  cmake_parse_arguments(CFP "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${target} MODULE ${CFP_SOURCES})
  set_target_properties(${target} PROPERTIES
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    CXX_STANDARD 17
    CXX_STANDARD_REQUIRED ON
    PREFIX "lib")
  target_compile_definitions(${target} PRIVATE BOOST_DLL_USE_STD_FS)
  target_link_options(${target} PRIVATE "LINKER:--no-undefined")
  if(TARGET cloudfall_core)
    target_link_libraries(${target} PRIVATE cloudfall_core ${CFP_LIBRARIES})
    set_target_properties(${target} PROPERTIES
      LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CLOUDFALL_PLUGIN_SUBDIR}"
      INSTALL_RPATH "$ORIGIN/../..")
    if(CFP_OUTPUT_DIRECTORY)
      set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${CFP_OUTPUT_DIRECTORY}")
    endif()
    if(NOT CFP_NO_INSTALL)
      install(TARGETS ${target} LIBRARY DESTINATION ${CLOUDFALL_PLUGIN_SUBDIR})
    endif()
  else()
    target_link_libraries(${target} PRIVATE cloudfall::sdk ${CFP_LIBRARIES})
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  endif()
endfunction()

# cloudfall_add_test(<name> SOURCES <src>... [LIBRARIES <lib>...] [PLUGINS <plugin target>...]) : a
# Catch2 test executable registered with CTest (one test per TEST_CASE). In-tree only. PLUGINS: plugin
# libraries the test loads by name through the plugin manager; they are built first when present.
function(cloudfall_add_test name)
  cmake_parse_arguments(CFT "" "" "SOURCES;LIBRARIES;LABELS;PLUGINS" ${ARGN})
  add_executable(${name} ${CFT_SOURCES})
  foreach(_plugin ${CFT_PLUGINS})
    set_property(GLOBAL APPEND PROPERTY CLOUDFALL_TEST_PLUGINS "${name}|${_plugin}")
  endforeach()
  target_link_libraries(${name} PRIVATE cloudfall_catch_main cloudfall_core ${CFT_LIBRARIES})
  target_compile_definitions(${name} PRIVATE
    CLOUDFALL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CLOUDFALL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(_labels unit)
  if(CFT_LABELS)
    set(_labels ${CFT_LABELS})
  endif()
  # Test names are prefixed with the executable's name so that two plugins' tests never collide;
  # passive OpenMP waiting keeps concurrent test processes from spinning against each other.
  catch_discover_tests(${name} WORKING_DIRECTORY "${PROJECT_BINARY_DIR}" TEST_PREFIX "${name}: "
    PROPERTIES LABELS "${_labels}" ENVIRONMENT "OMP_WAIT_POLICY=passive"
    DISCOVERY_TIMEOUT 60)
endfunction()
