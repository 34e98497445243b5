# libcf_gravity_tree.so: Barnes-Hut tree self-gravity with quadrupoles (YAML `gravity: {plugin: tree}`).
# tree_walk.cpp holds the interaction loops: -fno-math-errno lets sqrt vectorise, -fno-trapping-math lets the
# kernel's pieces be computed and blended without branches (as in gravity_direct).
set_source_files_properties(src/tree_walk.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")

cloudfall_add_plugin(cf_gravity_tree
  SOURCES src/tree_walk.cpp src/tree_gravity.cpp src/plugin.cpp
  LIBRARIES OpenMP::OpenMP_CXX cloudfall_gravity_active)

# Benchmark (not a test): tree build and walk at N = 1e4, 1e5, 1e6 for three density profiles, and the
# accuracy against direct summation at N = 32k (docs/benchmarks.md "Tree gravity").
if(TARGET cloudfall_core)
  add_executable(cf_bench_tree_gravity bench/bench_tree_gravity.cpp src/tree_walk.cpp)
  target_link_libraries(cf_bench_tree_gravity PRIVATE cloudfall_core OpenMP::OpenMP_CXX)
  target_include_directories(cf_bench_tree_gravity PRIVATE src ${PROJECT_SOURCE_DIR}/core/include)
  target_compile_definitions(cf_bench_tree_gravity PRIVATE BOOST_DLL_USE_STD_FS)
  # the accuracy part loads `direct` by name
  set_property(GLOBAL APPEND PROPERTY CLOUDFALL_TEST_PLUGINS "cf_bench_tree_gravity|cf_gravity_direct")
endif()

if(CLOUDFALL_BUILD_TESTS OR NOT DEFINED CLOUDFALL_BUILD_TESTS)
  # `direct` (the reference) and the run's plugins are created by name through the plugin manager.
  cloudfall_add_test(test_gravity_tree
    SOURCES tests/test_tree_gravity.cpp src/tree_walk.cpp src/tree_gravity.cpp
            ${PROJECT_SOURCE_DIR}/tests/validation/validation_support.cpp
    LIBRARIES OpenMP::OpenMP_CXX cloudfall_gravity_active cloudfall_active_testing
    PLUGINS cf_gravity_tree cf_gravity_direct cf_hydro_sph cf_eos_ideal_gas cf_ic_random_sphere
            cf_integrator_predictor_corrector)
  target_include_directories(test_gravity_tree PRIVATE src ${PROJECT_SOURCE_DIR}/tests/validation
                                                       ${PROJECT_SOURCE_DIR}/core/include)
  add_dependencies(test_gravity_tree cloudfall)
endif()
