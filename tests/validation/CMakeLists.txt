# Physics validations that run the whole host (labelled "validation").
cloudfall_add_test(test_validation_nbody SOURCES test_nbody.cpp validation_support.cpp LABELS validation)
target_include_directories(test_validation_nbody PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
cloudfall_add_test(test_validation_multigrid SOURCES test_multigrid_e2e.cpp validation_support.cpp LABELS validation)
target_include_directories(test_validation_multigrid PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
cloudfall_add_test(test_validation_cooling SOURCES test_cooling_e2e.cpp validation_support.cpp LABELS validation)
target_include_directories(test_validation_cooling PRIVATE ${PROJECT_SOURCE_DIR}/core/include)

# The Evrard (1988) collapse to t = 3 (issues 3, 11), adaptive h + tree gravity: ~3-4 minutes on two shared cores.
cloudfall_add_test(test_validation_evrard SOURCES test_evrard.cpp validation_support.cpp LABELS validation)
target_include_directories(test_validation_evrard PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
cloudfall_add_test(test_validation_paper SOURCES test_paper_direction.cpp validation_support.cpp LABELS validation)
target_include_directories(test_validation_paper PRIVATE ${PROJECT_SOURCE_DIR}/core/include)

# Every shipped module round-trips its state between steps exactly (issue 9 item 5): a few steps
# with the core's driver, save, resume into fresh modules, two more steps, bit for bit. The SDK's
# point_mass example is built beside it so that the example's save/restore is checked too.
cloudfall_add_plugin(cf_gravity_point_mass SOURCES ${PROJECT_SOURCE_DIR}/sdk/examples/point_mass/src/point_mass.cpp
  OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/sdk_example_plugins NO_INSTALL)
cloudfall_add_test(test_module_state
  SOURCES test_module_state.cpp module_state_support.cpp ${PROJECT_SOURCE_DIR}/core/src/run/core_driver.cpp)
target_include_directories(test_module_state PRIVATE ${PROJECT_SOURCE_DIR}/core/include ${PROJECT_SOURCE_DIR}/core/src/run)
add_dependencies(test_module_state cf_gravity_point_mass)

# A NaN or infinity in any particle field stops the run at the stage that made it (issue 10):
# the core's driver, stepped by hand, with the nan_injector fixture (tests/plugins/).
cloudfall_add_test(test_finite_stop SOURCES test_finite_stop.cpp ${PROJECT_SOURCE_DIR}/core/src/run/core_driver.cpp)
target_include_directories(test_finite_stop PRIVATE ${PROJECT_SOURCE_DIR}/core/include ${PROJECT_SOURCE_DIR}/core/src/run)
if(TARGET cloudfall_fixtures)
  add_dependencies(test_finite_stop cloudfall_fixtures)
endif()

# Individual time steps (issue 12): the Sedov blast with and without the limiter, against global steps.
cloudfall_add_test(test_validation_timesteps SOURCES test_individual_steps.cpp validation_support.cpp LABELS validation)
target_include_directories(test_validation_timesteps PRIVATE ${PROJECT_SOURCE_DIR}/core/include)

# Sink particles (issue 13): conservation through creation and accretion (~20 s), and the
# Boss-Bodenheimer binary (about a minute on idle cores, label long).
cloudfall_add_test(test_validation_sinks SOURCES test_sinks.cpp validation_support.cpp LABELS validation)
target_include_directories(test_validation_sinks PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
cloudfall_add_test(test_validation_boss_bodenheimer SOURCES test_boss_bodenheimer.cpp validation_support.cpp LABELS long)
target_include_directories(test_validation_boss_bodenheimer PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
