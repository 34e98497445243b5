cmake_minimum_required(VERSION 3.18)
project(cloudfall VERSION 0.6.0 DESCRIPTION "SPH simulation host for star-formation hydrodynamics" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(CLOUDFALL_BUILD_TESTS "Build the Catch2 tests" ON)
option(CLOUDFALL_NATIVE "Optimise for this machine (-march=native)" OFF)

include(GNUInstallDirs)
# The build tree mirrors the install tree, so that the executable finds its plugins the same way in both.
set(CLOUDFALL_PLUGIN_SUBDIR "${CMAKE_INSTALL_LIBDIR}/cloudfall/plugins")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
# MPI (issue 14, docs/mpi.md): one binary, serial as before or under mpirun; HDF5 is the parallel
# build (Debian libhdf5-openmpi-dev) so that a snapshot is one file written by every rank.
find_package(MPI REQUIRED COMPONENTS C)
add_compile_definitions(OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)  # the C API only (mpi.h from C++)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "cloudfall needs the parallel HDF5 library (Debian: libhdf5-openmpi-dev; scripts/install-deps "
                      "installs it). Found ${HDF5_C_LIBRARIES} through ${HDF5_C_COMPILER_EXECUTABLE}: if that is the "
                      "serial library cached by an earlier configure, delete ${CMAKE_BINARY_DIR}/CMakeCache.txt")
endif()
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(spdlog REQUIRED)  # the run log, behind the SDK's Log (Debian libspdlog-dev, libfmt-dev)
find_package(CLI11 REQUIRED)   # the command line (Debian libcli11-dev)
if(TARGET yaml-cpp AND NOT TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp::yaml-cpp ALIAS yaml-cpp)  # yaml-cpp 0.7 exports the target without a namespace
endif()

add_compile_options(-Wall -Wextra)
if(CLOUDFALL_NATIVE)
  add_compile_options(-march=native)
endif()
# Sanitizers for everything built here, the core, the CLI, the tests and every plugin:
# -DCLOUDFALL_SANITIZE=address,undefined (docs/design.md "Sanitizer build"; CTest sanitize.examples).
set(CLOUDFALL_SANITIZE "" CACHE STRING "Sanitizers for every target, plugins included, e.g. address,undefined (empty: none)")
if(CLOUDFALL_SANITIZE)
  add_compile_options(-fsanitize=${CLOUDFALL_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CLOUDFALL_SANITIZE})
endif()

include(sdk/cmake/CloudfallPlugin.cmake)

add_subdirectory(core)
add_subdirectory(sdk)

if(CLOUDFALL_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  add_subdirectory(tests)
endif()

# Code shared by several plugins (static libraries they link; never another plugin's sources).
add_subdirectory(shared)

# Every plugin is its own folder with its own CMakeLists.txt.
file(GLOB _plugin_dirs LIST_DIRECTORIES true "${PROJECT_SOURCE_DIR}/plugins/*")
list(SORT _plugin_dirs)
set(CLOUDFALL_ONLY_PLUGINS "" CACHE STRING "Build only these plugin folders (e.g. \"hydro_sph;eos_ideal_gas\"); empty: all")
foreach(_dir ${_plugin_dirs})
  get_filename_component(_name ${_dir} NAME)
  if(CLOUDFALL_ONLY_PLUGINS AND NOT _name IN_LIST CLOUDFALL_ONLY_PLUGINS)
    continue()
  endif()
  if(EXISTS "${_dir}/CMakeLists.txt")
    add_subdirectory(${_dir})
    # Each built plugin's README and example run file: share/doc/cloudfall/plugins/<folder>/.
    foreach(_doc README.md example.yaml)
      if(EXISTS "${_dir}/${_doc}")
        install(FILES "${_dir}/${_doc}" DESTINATION ${CMAKE_INSTALL_DOCDIR}/plugins/${_name})
      endif()
    endforeach()
  endif()
endforeach()

# Tests that create another plugin by name (cloudfall_add_test(... PLUGINS cf_eos_molecular)) are built
# after it when it is part of this build; without it they fail with the plugin manager's message.
get_property(_test_plugins GLOBAL PROPERTY CLOUDFALL_TEST_PLUGINS)
foreach(_pair ${_test_plugins})
  string(REPLACE "|" ";" _pair "${_pair}")
  list(GET _pair 0 _test)
  list(GET _pair 1 _plugin)
  if(TARGET ${_plugin})
    add_dependencies(${_test} ${_plugin})
  endif()
endforeach()

install(DIRECTORY share/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cloudfall PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cloudfall/configs)
# The documentation: share/doc/cloudfall/ (README.md, docs/, plugins/*/README.md, examples/).
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)

# `cmake --build build --target bench` runs every cf_bench_* program and writes docs/benchmarks.md.
add_custom_target(bench
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/run-benchmarks ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "Running benchmarks (docs/benchmarks.md)")
foreach(_b cf_bench_direct cf_bench_tree_gravity cf_bench_sph cf_bench_sph_adaptive cf_bench_multigrid cf_bench_thermo
        cf_bench_finite_check)
  if(TARGET ${_b})
    add_dependencies(bench ${_b})
  endif()
endforeach()
# scripts/bench-mpi runs the `cloudfall` executable on these plugins' runs (Evrard, the cooling disk).
foreach(_p cloudfall cf_ic_sphere cf_ic_maclaurin_disk cf_eos_ideal_gas cf_eos_molecular cf_cooling_h2_co cf_hydro_sph
        cf_gravity_tree cf_gravity_multigrid cf_integrator_predictor_corrector cf_diagnostics_ml91_stability
        cf_diagnostics_jeans_monitor)
  if(TARGET ${_p})
    add_dependencies(bench ${_p})
  endif()
endforeach()
foreach(_p cf_ic_random_sphere cf_eos_isothermal cf_eos_molecular cf_cooling_h2_co cf_hydro_sph cf_gravity_multigrid
        cf_integrator_predictor_corrector)
  if(TARGET cf_bench_finite_check AND TARGET ${_p})
    add_dependencies(cf_bench_finite_check ${_p})
  endif()
endforeach()
