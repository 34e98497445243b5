# Links between modules as the user sees them (issue 9 item 3): `describe` says what a parameter
# defaults to; `check` fills jeans_monitor.neighbours from hydro.neighbours, warns by name when it
# is given different, and refuses h2_co fractions that differ from the EOS's, at the key.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(RC ${rc} PARENT_SCOPE)
  set(OUT "${out}" PARENT_SCOPE)
  set(ERR "${err}" PARENT_SCOPE)
endfunction()

run(${CLOUDFALL} describe jeans_monitor)
if(NOT RC EQUAL 0 OR NOT OUT MATCHES "defaults to hydro.neighbours when that module is present")
  message(FATAL_ERROR "describe jeans_monitor should say that neighbours defaults to hydro.neighbours:\n${OUT}\n${ERR}")
endif()
run(${CLOUDFALL} describe h2_co)
if(NOT RC EQUAL 0 OR NOT OUT MATCHES "defaults to the EOS's X")
  message(FATAL_ERROR "describe h2_co should say that hydrogen_fraction defaults to the EOS's:\n${OUT}\n${ERR}")
endif()

file(MAKE_DIRECTORY "${WORK_DIR}")
set(yaml "${WORK_DIR}/links.yaml")
file(WRITE "${yaml}" "run: {end_time: 0.01}
units: {mass: 1.0e4 Msun, length: 12.6 pc}
output: {dir: ${WORK_DIR}/out, overwrite: true}
initial_conditions: {plugin: sphere, particles: 500, temperature: 70 K}
eos: {plugin: molecular}
hydro: {plugin: sph, neighbours: 40}
cooling: {plugin: h2_co}
integrator: {plugin: predictor_corrector}
diagnostics:
  - {plugin: jeans_monitor}
")
run(${CLOUDFALL} check "${yaml}")
if(NOT RC EQUAL 0)
  message(FATAL_ERROR "check links.yaml failed:\n${ERR}")
endif()
string(REGEX MATCHALL "neighbours: 40" hits "${OUT}")
list(LENGTH hits n)
if(NOT n EQUAL 2 OR ERR MATCHES "fallback-mismatch")
  message(FATAL_ERROR "jeans_monitor.neighbours should be hydro's 40 (resolved configuration):\n${OUT}\n${ERR}")
endif()

run(${CLOUDFALL} check "${yaml}" --set diagnostics.0.neighbours=64)
if(NOT RC EQUAL 0 OR NOT ERR MATCHES "warning: \\[fallback-mismatch\\] --set diagnostics.0.neighbours: diagnostics.0.neighbours: 64.0 differs from hydro.neighbours = 40.0")
  message(FATAL_ERROR "a different jeans_monitor.neighbours should be a named warning:\n${ERR}")
endif()

run(${CLOUDFALL} check "${yaml}" --set cooling.hydrogen_fraction=0.7)
if(RC EQUAL 0 OR NOT ERR MATCHES "cooling.hydrogen_fraction: 0.7 differs from the EOS's hydrogen mass fraction X 0.75")
  message(FATAL_ERROR "an h2_co hydrogen_fraction different from the EOS's should be an error at the key:\n${ERR}")
endif()
run(${CLOUDFALL} check "${yaml}" --set cooling.hydrogen_fraction=0.75 --set cooling.helium_fraction=0.25)
if(NOT RC EQUAL 0)
  message(FATAL_ERROR "h2_co fractions equal to the EOS's should be accepted:\n${ERR}")
endif()
