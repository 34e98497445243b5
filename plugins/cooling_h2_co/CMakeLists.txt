# libcf_cooling_h2_co.so: the `h2_co` cooling of ML91 sec. 4 with the implicit update of sec. 5
# (YAML `cooling: {plugin: h2_co}`). It uses y(T, rho) of ML91 eq. 3.4 from the molecular EOS
# folder (for `cloudfall tabulate`); in a run, u(T) and mu(T) come from the run's EOS.
set(CF_EOS_MOLECULAR_SRC ${CMAKE_CURRENT_SOURCE_DIR}/../eos_molecular/src)
set(CF_H2_CO_PHYSICS src/h2_co_cooling_physics.cpp src/h2_co_cooling_table.cpp
                     ${CF_EOS_MOLECULAR_SRC}/molecular_eos_physics.cpp)

cloudfall_add_plugin(cf_cooling_h2_co
  SOURCES src/plugin.cpp src/h2_co_cooling.cpp ${CF_H2_CO_PHYSICS}
  LIBRARIES OpenMP::OpenMP_CXX)
target_include_directories(cf_cooling_h2_co PRIVATE src ${CF_EOS_MOLECULAR_SRC})

if(CLOUDFALL_BUILD_TESTS)
  # the molecular EOS (table and plugin class) provides u(T) in the tests
  set(CF_H2_CO_TEST_EOS ${CF_EOS_MOLECULAR_SRC}/molecular_table.cpp ${CF_EOS_MOLECULAR_SRC}/molecular_eos.cpp)
  cloudfall_add_test(test_cooling_h2_co
    SOURCES tests/test_h2_co_cooling.cpp tests/test_cooling_table.cpp tests/test_implicit_energy.cpp
            tests/test_h2_co_cooling_plugin.cpp src/h2_co_cooling.cpp ${CF_H2_CO_PHYSICS} ${CF_H2_CO_TEST_EOS}
    LIBRARIES OpenMP::OpenMP_CXX)
  target_include_directories(test_cooling_h2_co PRIVATE src ${CF_EOS_MOLECULAR_SRC})
  # static parcel against an independent ODE integration (a few seconds)
  cloudfall_add_test(test_cooling_h2_co_parcel
    SOURCES tests/test_static_parcel.cpp ${CF_H2_CO_PHYSICS} ${CF_EOS_MOLECULAR_SRC}/molecular_table.cpp
    LIBRARIES OpenMP::OpenMP_CXX
    LABELS validation)
  target_include_directories(test_cooling_h2_co_parcel PRIVATE src ${CF_EOS_MOLECULAR_SRC})
endif()

# cf_bench_thermo: ns per particle of the molecular EOS and of the implicit cooling update
# (scripts/run-benchmarks); plain executable, linked to the core like the tests.
add_executable(cf_bench_thermo bench/bench_cooling.cpp src/h2_co_cooling.cpp ${CF_H2_CO_PHYSICS}
               ${CF_EOS_MOLECULAR_SRC}/molecular_table.cpp ${CF_EOS_MOLECULAR_SRC}/molecular_eos.cpp)
target_include_directories(cf_bench_thermo PRIVATE src ${CF_EOS_MOLECULAR_SRC})
target_link_libraries(cf_bench_thermo PRIVATE cloudfall_core OpenMP::OpenMP_CXX)
