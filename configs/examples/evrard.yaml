# Adiabatic collapse of a cold gas sphere (Evrard 1988): rho ~ 1/r, M = R = G = 1, u0 = 0.05 GM/R,
# gamma 5/3, SPH + direct gravity, to t = 3 through collapse, bounce (t ~ 1.1) and the outgoing shock.
#   cloudfall run configs/examples/evrard.yaml
#   /usr/bin/python3 share/scripts/cf_energy.py out/evrard/stats.csv -o out/evrard/energy.png
# The bcc lattice stretched radially to rho ~ 1/r (less noise than random placement: E_pot(0) is
# -0.66673 against the exact -2/3). u is given directly (internal_energy, code units), not through T.
# Adaptive h (grad-h SPH): it conserved energy 7x better than global h at N = 4015 (max 1.3e-4 against
# 9.4e-4 over 0 <= t <= 3), puts the peaks at the 1D reference's times, and avoids global h's spurious
# re-contraction after t ~ 2 (docs/validation-evrard.md). At N = 9985: 1.3e-4 through the bounce (measured
# to t = 1.41); with global h, 8.6e-4 to t = 3. It costs ~5x the CPU of global h: ~1400 steps, expect
# ~20-30 min on 2 shared cores.
run:     {end_time: 3.0, seed: 1}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/evrard, snapshot_interval: 0.1}
initial_conditions: {plugin: sphere, particles: 10000, profile: inverse_r, internal_energy: 0.05}
eos:        {plugin: ideal_gas, gamma: 1.6666666666666667, mu: 2.33}
hydro:      {plugin: sph, smoothing: adaptive, neighbours: 50}
gravity:    {plugin: direct, softening: 0.02}   # fixed: a softening that follows h would not conserve energy
integrator: {plugin: predictor_corrector}
