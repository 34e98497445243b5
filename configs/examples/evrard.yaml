# Adiabatic collapse of a cold gas sphere (Evrard 1988): M = R = G = 1, u0 = 0.05 GM/R, gamma 5/3,
# SPH + direct gravity, through collapse and bounce.  cloudfall run configs/examples/evrard.yaml
# Evrard's sphere has rho ~ 1/r; the initial conditions offer uniform spheres only, so this is the
# uniform-density variant (free-fall time 1.11, bounce near t = 1.35) until `random_sphere` gains a
# density profile. u0 = 0.05 is T = 32.14 K for mu = 2.33 in these units (u = 1.5 zeta T).
run:     {end_time: 3.0, seed: 1}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/evrard, snapshot_interval: 0.1}
initial_conditions: {plugin: random_sphere, particles: 8000, temperature: 32.14 K}
eos:        {plugin: ideal_gas, gamma: 1.6666666666666667, mu: 2.33}
hydro:      {plugin: sph, smoothing: global, neighbours: 50}
gravity:    {plugin: direct, softening: 0.02}
integrator: {plugin: predictor_corrector}
