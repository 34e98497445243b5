# Validation (tests/validation/test_nbody.cpp): cold uniform sphere (the smooth bcc `sphere`, which
# has no Poisson noise), direct gravity, snapshots at t = 0.5 and 0.9 compared with the analytic
# free-fall solution.
run:     {end_time: 0.9, seed: 11, dt_max: 0.005}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/freefall_validation, snapshot_interval: 0.1}
initial_conditions: {plugin: sphere, particles: 4000, temperature: 10 K}
gravity: {plugin: direct, softening: 0.01}
