# Validation (tests/validation/test_evrard.cpp, issue 3): the Evrard (1988) collapse of
# configs/examples/evrard.yaml (rho ~ 1/r on the stretched bcc lattice, M = R = G = 1, u0 = 0.05 GM/R,
# gamma 5/3, direct gravity with fixed softening 0.02, t = 0 ... 3) at the issue's N ~ 10^4 (9985
# particles) with global instead of adaptive h, so that it fits the CI budget: measured 90 s under
# ctest on two idle cores, max |dE|/E = 8.6e-4. Adaptive h conserves energy to 1.3e-4 but costs ~5x
# the CPU (docs/validation-evrard.md). No snapshots: the test reads stats.csv, one row per step.
run:     {end_time: 3.0, seed: 1}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/evrard_validation, snapshot_interval: 0}
initial_conditions: {plugin: sphere, particles: 10000, profile: inverse_r, internal_energy: 0.05}
eos:        {plugin: ideal_gas, gamma: 1.6666666666666667, mu: 2.33}
hydro:      {plugin: sph, smoothing: global, neighbours: 50}
gravity:    {plugin: direct, softening: 0.02}   # fixed: a softening that follows h would not conserve energy
integrator: {plugin: predictor_corrector}
