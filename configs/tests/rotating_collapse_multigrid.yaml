# Validation (tests/validation/test_multigrid_e2e.cpp, issue 5): 200 steps of a rotating isothermal
# collapse with SPH and multigrid gravity; linear and angular momentum from stats.csv, the momentum
# scale sum m|v| from snapshot_0000. ML91's smooth cloud: bcc sphere of 4015 particles (the lattice
# has no Poisson noise), 70 K, v_equator 2.2 km/s (Omega = 1.19 code), global h, the default
# multigrid (80,000 cells). The step is not capped: 200 steps reach t = 3.57 (rho_max ~ 9, 40x the
# mean), through the first collapse (t_ff = 1.11) into the rotating flattened phase.
run:     {end_time: 10.0, max_steps: 200, seed: 7}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/rotating_collapse_multigrid, snapshot_interval: 0}
initial_conditions: {plugin: sphere, particles: 4000, temperature: 70 K, v_equator: 2.2 km/s}
eos:        {plugin: isothermal, temperature: 70 K, mu: 2.33}
hydro:      {plugin: sph, smoothing: global, neighbours: 50}
gravity:    {plugin: multigrid}
integrator: {plugin: predictor_corrector}
