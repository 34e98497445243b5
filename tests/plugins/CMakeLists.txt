# Test fixtures: plugins that are wrong on purpose. They go to their own folder, never installed.
set(CLOUDFALL_FIXTURE_DIR "${PROJECT_BINARY_DIR}/tests/fixtures" CACHE INTERNAL "")
cloudfall_add_plugin(cf_gravity_abi_mismatch SOURCES src/abi_mismatch.cpp
  OUTPUT_DIRECTORY ${CLOUDFALL_FIXTURE_DIR} NO_INSTALL)
target_compile_definitions(cf_gravity_abi_mismatch PRIVATE CLOUDFALL_SDK_ABI=999)
cloudfall_add_plugin(cf_gravity_throwing SOURCES src/throwing.cpp OUTPUT_DIRECTORY ${CLOUDFALL_FIXTURE_DIR} NO_INSTALL)
cloudfall_add_plugin(cf_hydro_misnamed SOURCES src/misnamed.cpp OUTPUT_DIRECTORY ${CLOUDFALL_FIXTURE_DIR} NO_INSTALL)
add_custom_target(cloudfall_fixtures DEPENDS cf_gravity_abi_mismatch cf_gravity_throwing cf_hydro_misnamed)

# Plugin-name mistakes, in a folder of their own (tests/cli/plugin_names.cmake, test_plugin_loader).
set(CLOUDFALL_NAMING_FIXTURE_DIR "${PROJECT_BINARY_DIR}/tests/fixtures/naming" CACHE INTERNAL "")
cloudfall_add_plugin(cf_hydro_wrong_prefix SOURCES src/wrong_prefix.cpp
  OUTPUT_DIRECTORY ${CLOUDFALL_NAMING_FIXTURE_DIR} NO_INSTALL)
cloudfall_add_plugin(cf_gravity_no_macro SOURCES src/no_macro.cpp OUTPUT_DIRECTORY ${CLOUDFALL_NAMING_FIXTURE_DIR} NO_INSTALL)
cloudfall_add_plugin(cf_gravity_unprefixed SOURCES src/unprefixed.cpp
  OUTPUT_DIRECTORY ${CLOUDFALL_NAMING_FIXTURE_DIR} NO_INSTALL)
set_target_properties(cf_gravity_unprefixed PROPERTIES OUTPUT_NAME gravity_unprefixed)  # libgravity_unprefixed.so
add_dependencies(cloudfall_fixtures cf_hydro_wrong_prefix cf_gravity_no_macro cf_gravity_unprefixed)

# A plugin of a role the core does not know (tests/unit/test_role_registry.cpp registers it).
cloudfall_add_plugin(cf_tracer_counter SOURCES src/tracer_counter.cpp OUTPUT_DIRECTORY ${CLOUDFALL_FIXTURE_DIR} NO_INSTALL)
target_include_directories(cf_tracer_counter PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
add_dependencies(cloudfall_fixtures cf_tracer_counter)
# Initial conditions with sink particles beside the gas (tests/unit/test_particle_types.cpp,
# test_sink_output.cpp).
cloudfall_add_plugin(cf_ic_gas_and_sink SOURCES src/gas_and_sink.cpp OUTPUT_DIRECTORY ${CLOUDFALL_FIXTURE_DIR} NO_INSTALL)
target_include_directories(cf_ic_gas_and_sink PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
add_dependencies(cloudfall_fixtures cf_ic_gas_and_sink)
# Writes a NaN or an infinity into a chosen field at a chosen step (tests/validation/test_finite_stop.cpp).
cloudfall_add_plugin(cf_heating_nan_injector SOURCES src/nan_injector.cpp OUTPUT_DIRECTORY ${CLOUDFALL_FIXTURE_DIR} NO_INSTALL)
add_dependencies(cloudfall_fixtures cf_heating_nan_injector)
