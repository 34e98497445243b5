# Validation (plugins/hydro_sph/tests/test_sph_validation.cpp): adiabatic collapse of a cold,
# slowly rotating uniform gas sphere (M = R = G = 1) through bounce, SPH + direct gravity: the
# Evrard (1988) test with a uniform instead of a 1/r density profile (the 1/r version is
# configs/tests/evrard.yaml). u0 = 0.05 GM/R (Evrard's value): T = 32.14 K for mu = 2.33 in these
# units (zeta(70 K) = 0.0726, u = 1.5 zeta T). Checks: total energy, momentum and angular
# momentum through collapse (t_ff = 1.11) and bounce (maximum compression near t = 1.35).
run:     {end_time: 1.6, seed: 3}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/adiabatic_collapse, snapshot_interval: 0.4}
initial_conditions: {plugin: random_sphere, particles: 2000, temperature: 32.14 K, omega: 0.2}
eos:        {plugin: ideal_gas, gamma: 1.6666666666666667, mu: 2.33}
hydro:      {plugin: sph, smoothing: global, neighbours: 50}
gravity:    {plugin: direct, softening: 0.02}   # fixed: a softening that follows h would not conserve energy
integrator: {plugin: predictor_corrector}
