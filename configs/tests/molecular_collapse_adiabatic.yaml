# Validation (tests/validation/test_cooling_e2e.cpp, issue 4): energy bookkeeping with the molecular
# EOS and H2 + CO cooling. ML91's smooth cloud at reduced N: bcc sphere of 1989 particles, 70 K,
# v_equator 2.2 km/s; SPH global h; direct gravity with a fixed softening (conservative, as in
# configs/tests/adiabatic_collapse.yaml); the step capped at 0.005 (240 steps to t = 1.2 = 1.08 t_ff).
# This is the adiabatic twin of molecular_collapse_cooling.yaml (that run without its cooling
# section): e_tot conserved, e_rad = 0. With 70 K of pressure support it contracts slowly (rho_max
# 0.24 -> 0.51 by t = 1.2; the outer layers expand and cool adiabatically, t_min 70 -> 47 K).
run:     {end_time: 1.2, seed: 3, dt_max: 0.005}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/molecular_collapse_adiabatic, snapshot_interval: 0}
initial_conditions: {plugin: sphere, particles: 2000, temperature: 70 K, v_equator: 2.2 km/s}
eos:        {plugin: molecular}
hydro:      {plugin: sph, smoothing: global, neighbours: 50}
gravity:    {plugin: direct, softening: 0.02}
integrator: {plugin: predictor_corrector}
