# Validation (tests/validation/test_nbody.cpp): 100 steps of a rotating random sphere under direct
# gravity; linear and angular momentum from stats.csv.
run:     {end_time: 10.0, max_steps: 100, seed: 5, dt_max: 0.005}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/rotating_conservation, snapshot_interval: 0}
initial_conditions: {plugin: random_sphere, particles: 2000, temperature: 10 K, v_equator: 2.2 km/s}
gravity: {plugin: direct, softening: 0.02}
