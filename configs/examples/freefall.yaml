# Pressure-free collapse of a cold uniform sphere under direct-sum gravity.
# The analytic answer: every shell reaches the centre at t_ff = pi / (2 sqrt 2) = 1.1107 tau.
#   cloudfall run configs/examples/freefall.yaml
# Swap the gravity module with a one-word edit: `plugin: multigrid`, or `plugin: none`.
run:     {end_time: 0.9, max_steps: 100000, seed: 1, dt_max: 0.005}   # times in code units (tau)
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/freefall, snapshot_interval: 0.1, log_interval_steps: 1}
initial_conditions: {plugin: random_sphere, particles: 4000, temperature: 10 K, omega: 0.0}
gravity: {plugin: direct, softening: 0.02}
integrator: {plugin: predictor_corrector}
