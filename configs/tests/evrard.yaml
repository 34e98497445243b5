# Validation (tests/validation/test_evrard.cpp, issue 3): the Evrard (1988) collapse of
# configs/examples/evrard.yaml (rho ~ 1/r on the stretched bcc lattice, M = R = G = 1, u0 = 0.05 GM/R,
# gamma 5/3, direct gravity with fixed softening 0.02, t = 0 ... 3) at 4000 (4015) instead of ~10^4
# particles and with global instead of adaptive h, so that it fits the CI budget of ~3 minutes on two
# shared cores: measured 107 s (68 s under ctest), max |dE|/E = 9.4e-4. Adaptive h at this N conserves
# energy to 1.3e-4 but took ~5x the CPU; the N = 9985 global-h run ~4 CPU-minutes per thread
# (docs/validation-evrard.md). No snapshots: the test reads stats.csv, one row per step.
run:     {end_time: 3.0, seed: 1}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/evrard_validation, snapshot_interval: 0}
initial_conditions: {plugin: sphere, particles: 4000, profile: inverse_r, internal_energy: 0.05}
eos:        {plugin: ideal_gas, gamma: 1.6666666666666667, mu: 2.33}
hydro:      {plugin: sph, smoothing: global, neighbours: 50}
gravity:    {plugin: direct, softening: 0.02}   # fixed: a softening that follows h would not conserve energy
integrator: {plugin: predictor_corrector}
