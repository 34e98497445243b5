# Validation (tests/validation/test_multigrid_e2e.cpp, issue 5): an example run with its gravity
# switched from direct to multigrid -- the uniform-density adiabatic collapse of the original
# configs/examples/evrard.yaml (random sphere, u0 = 0.05 GM/R = 32.14 K for mu = 2.33, gamma 5/3,
# SPH global h; that example now uses a bcc rho ~ 1/r sphere), at 4000 particles, slowly rotating
# (omega 0.2, as configs/tests/adiabatic_collapse.yaml) so that angular momentum is a diagnostic,
# and dt_max 0.01 so that both runs take the same steps (100 steps to t ~ 1.0, just before bounce).
# The direct run is this file with  --set gravity.plugin=direct --set gravity.softening=0.02
# (the example's gravity section).
run:     {end_time: 3.0, max_steps: 100, seed: 1, dt_max: 0.01}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/gravity_switch, snapshot_interval: 0}
initial_conditions: {plugin: random_sphere, particles: 4000, temperature: 32.14 K, omega: 0.2}
eos:        {plugin: ideal_gas, gamma: 1.6666666666666667, mu: 2.33}
hydro:      {plugin: sph, smoothing: global, neighbours: 50}
gravity:    {plugin: multigrid}
integrator: {plugin: predictor_corrector}
