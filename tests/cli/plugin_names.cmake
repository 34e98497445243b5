# Plugin-name mistakes through the command line: one error (exit 1) naming the file, what it
# calls itself and the file name to use; a plugin file without the cf_ prefix is warned about.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(RC ${rc} PARENT_SCOPE)
  set(ERR "${err}" PARENT_SCOPE)
endfunction()
function(expect what pattern)
  if(NOT ERR MATCHES "${pattern}")
    message(FATAL_ERROR "${what}: the message does not match '${pattern}':\n${ERR}")
  endif()
endfunction()
function(expect_one_error what)
  if(RC EQUAL 0)
    message(FATAL_ERROR "${what}: exit code 0")
  endif()
  string(REGEX MATCHALL "error: " errors "${ERR}")
  list(LENGTH errors n)
  if(NOT n EQUAL 1 OR ERR MATCHES "unknown plugin|did you mean")
    message(FATAL_ERROR "${what}: expected one error and no 'unknown plugin', got:\n${ERR}")
  endif()
endfunction()
file(MAKE_DIRECTORY "${WORK_DIR}")
set(ic "initial_conditions: {plugin: random_sphere, particles: 20}\n")

# The file says 'misnamed', the library registers 'other_name': by either name, one error.
foreach(name misnamed other_name)
  file(WRITE "${WORK_DIR}/${name}.yaml" "plugin_path: ${FIXTURES}\n${ic}hydro: {plugin: ${name}}\n")
  run(${CLOUDFALL} check "${WORK_DIR}/${name}.yaml")
  expect_one_error("hydro: {plugin: ${name}}")
  expect("hydro: {plugin: ${name}}" "libcf_hydro_misnamed.so to libcf_hydro_other_name.so")
endforeach()

# A gravity plugin in a libcf_hydro_ file: which role it plays, and its right file name.
file(WRITE "${WORK_DIR}/wrong_prefix.yaml" "plugin_path: ${FIXTURES}/naming\n${ic}gravity: {plugin: wrong_prefix}\n")
run(${CLOUDFALL} check "${WORK_DIR}/wrong_prefix.yaml")
expect_one_error("wrong prefix")
expect("wrong prefix" "registers 'wrong_prefix' in the gravity role.*rename libcf_hydro_wrong_prefix.so to libcf_gravity_wrong_prefix.so")
run(${CLOUDFALL} describe wrong_prefix --plugin-path "${FIXTURES}/naming")
expect_one_error("describe wrong_prefix")

# `cloudfall plugins` lists what it finds and warns about every naming mistake.
run(${CLOUDFALL} plugins --plugin-path "${FIXTURES}/naming")
expect("plugins" "warning: ignored [^\n]*libgravity_unprefixed.so[^\n]*rename libgravity_unprefixed.so to libcf_gravity_unprefixed.so")
expect("plugins" "warning: a run cannot select 'wrong_prefix'")
expect("plugins" "libcf_gravity_no_macro.so is not a cloudfall plugin[^\n]*CLOUDFALL_PLUGIN\\(Class, \"name\", \"version\"\\)")

# A run file naming the unprefixed plugin: one error with the file name to use.
file(WRITE "${WORK_DIR}/unprefixed.yaml" "plugin_path: ${FIXTURES}/naming\n${ic}gravity: {plugin: unprefixed}\n")
run(${CLOUDFALL} check "${WORK_DIR}/unprefixed.yaml")
expect_one_error("unprefixed")
expect("unprefixed" "rename libgravity_unprefixed.so to libcf_gravity_unprefixed.so")

# The forgotten registration macro is named.
file(WRITE "${WORK_DIR}/no_macro.yaml" "plugin_path: ${FIXTURES}/naming\n${ic}gravity: {plugin: no_macro}\n")
run(${CLOUDFALL} check "${WORK_DIR}/no_macro.yaml")
expect_one_error("no macro")
expect("no macro" "CLOUDFALL_PLUGIN\\(Class, \"name\", \"version\"\\)")
