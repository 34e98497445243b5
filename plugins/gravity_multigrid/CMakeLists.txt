# libcf_gravity_multigrid.so: self-gravity by the two-box multigrid scheme of ML91 sec. 6
# (YAML `gravity: {plugin: multigrid}`). The numerics (src/grid3d.hpp ... multigrid_gravity.cpp) depend on
# nothing but the standard library and OpenMP; multigrid_plugin.cpp and plugin_entry.cpp wrap them.
# sink_coupling.cpp (the sinks' direct sums, with the SDK's softened kernel): -fno-math-errno lets sqrt
# vectorise, -fno-trapping-math lets the kernel's pieces be blended without branches (as in gravity_direct).
set_source_files_properties(src/sink_coupling.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
set(_mg_numerics
  src/mehrstellen.cpp
  src/grid_transfer.cpp
  src/multigrid_solver.cpp
  src/multipole.cpp
  src/mass_assignment.cpp
  src/self_potential.cpp
  src/multigrid_gravity.cpp)

cloudfall_add_plugin(cf_gravity_multigrid
  SOURCES ${_mg_numerics} src/sink_coupling.cpp src/multigrid_plugin.cpp src/plugin_entry.cpp
  LIBRARIES OpenMP::OpenMP_CXX cloudfall_gravity_active)

# Benchmark (not a test): time per solve, work, accuracy, speed-up over direct summation, scaling.
add_executable(cf_bench_multigrid bench/bench_multigrid.cpp ${_mg_numerics})
target_link_libraries(cf_bench_multigrid PRIVATE OpenMP::OpenMP_CXX)

if(CLOUDFALL_BUILD_TESTS OR NOT DEFINED CLOUDFALL_BUILD_TESTS)
  # Grid-level numerics: fourth-order convergence, multigrid work, determinism, transfers, multipoles.
  cloudfall_add_test(test_gravity_multigrid_solver
    SOURCES tests/test_solver.cpp ${_mg_numerics}
    LIBRARIES OpenMP::OpenMP_CXX)
  # Particle-level validation: analytic fields, binary, direct summation, momentum, degenerate cases.
  cloudfall_add_test(test_gravity_multigrid
    SOURCES tests/test_gravity.cpp ${_mg_numerics}
    LIBRARIES OpenMP::OpenMP_CXX
    LABELS validation)
  # The plugin wrapper: parameter spec, construction, metrics.
  cloudfall_add_test(test_gravity_multigrid_plugin
    SOURCES tests/test_plugin.cpp tests/test_sinks.cpp src/sink_coupling.cpp src/multigrid_plugin.cpp ${_mg_numerics}
    LIBRARIES OpenMP::OpenMP_CXX cloudfall_gravity_active cloudfall_active_testing)
  target_include_directories(test_gravity_multigrid_plugin PRIVATE src)
endif()
