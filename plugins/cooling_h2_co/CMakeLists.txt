# libcf_cooling_h2_co.so: the `h2_co` cooling of ML91 sec. 4 with the implicit update of sec. 5
# (YAML `cooling: {plugin: h2_co}`). In a run, y, X, u(T) and T(u) come from the run's EOS (the
# Eos role's composition queries); the shared library cloudfall_molecular (ML91 sec. 3) gives the
# rate table its interpolant and `cloudfall tabulate h2_co`, which has no EOS, y(T, rho) of eq. 3.4.
set(CF_H2_CO_PHYSICS src/h2_co_cooling_physics.cpp src/h2_co_cooling_table.cpp)

cloudfall_add_plugin(cf_cooling_h2_co
  SOURCES src/plugin.cpp src/h2_co_cooling.cpp ${CF_H2_CO_PHYSICS}
  LIBRARIES cloudfall_molecular OpenMP::OpenMP_CXX)
target_include_directories(cf_cooling_h2_co PRIVATE src)

if(CLOUDFALL_BUILD_TESTS)
  # the plugin-class tests run with the real molecular EOS, created by name through the plugin manager
  cloudfall_add_test(test_cooling_h2_co
    SOURCES tests/test_h2_co_cooling.cpp tests/test_cooling_table.cpp tests/test_implicit_energy.cpp
            tests/test_h2_co_cooling_plugin.cpp src/h2_co_cooling.cpp ${CF_H2_CO_PHYSICS}
    LIBRARIES cloudfall_molecular OpenMP::OpenMP_CXX cloudfall_active_testing
    PLUGINS cf_eos_molecular cf_eos_isothermal cf_eos_ideal_gas)
  target_include_directories(test_cooling_h2_co PRIVATE src ${PROJECT_SOURCE_DIR}/core/include)
  # static parcel against an independent ODE integration (a few seconds)
  cloudfall_add_test(test_cooling_h2_co_parcel
    SOURCES tests/test_static_parcel.cpp ${CF_H2_CO_PHYSICS}
    LIBRARIES cloudfall_molecular OpenMP::OpenMP_CXX
    LABELS validation)
  target_include_directories(test_cooling_h2_co_parcel PRIVATE src)
endif()

# cf_bench_thermo: ns per particle of the molecular EOS (loaded by name, as in a run) and of the
# implicit cooling update (scripts/run-benchmarks); plain executable, linked to the core like the tests.
add_executable(cf_bench_thermo bench/bench_cooling.cpp src/h2_co_cooling.cpp ${CF_H2_CO_PHYSICS})
target_include_directories(cf_bench_thermo PRIVATE src ${PROJECT_SOURCE_DIR}/core/include)
target_compile_definitions(cf_bench_thermo PRIVATE BOOST_DLL_USE_STD_FS)
target_link_libraries(cf_bench_thermo PRIVATE cloudfall_core cloudfall_molecular OpenMP::OpenMP_CXX)
set_property(GLOBAL APPEND PROPERTY CLOUDFALL_TEST_PLUGINS "cf_bench_thermo|cf_eos_molecular")
