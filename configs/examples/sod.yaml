# The Sod (1978) shock tube in 3D (the same run the validation test compares with the exact
# Riemann solution):  cloudfall run configs/examples/sod.yaml
# gamma = 1.4; left rho = 1, P = 1 (u = 2.5), right rho = 0.125, P = 0.1 (u = 2.0); body-centred
# lattices with spacings 1/24 and 1/12 (equal particle masses), periodic on every axis (the second
# interface at x = +-1 is 0.5 away from the region compared); at t = 0.2 compared with the exact
# Riemann solution for |x| < 0.5. Code units throughout (the `units` are irrelevant here).
# 100 neighbours: the rarefaction stretches the lattice 2.3 times along x only, and with ~50
# neighbours the stretched planes are too far apart for the kernel (density biased high).
run:     {end_time: 0.2, seed: 1}
output:  {dir: out/sod, snapshot_interval: 0.05}
initial_conditions:
  - {plugin: lattice, type: bcc, box_min: [-1.0, 0.0, 0.0], box_max: [0.0, 0.5, 0.5], spacing: 0.041666666666666664,
     density: 1.0, internal_energy: 2.5, periodic: xyz}
  - {plugin: lattice, type: bcc, box_min: [0.0, 0.0, 0.0], box_max: [1.0, 0.5, 0.5], spacing: 0.08333333333333333,
     density: 0.125, internal_energy: 2.0, periodic: xyz}
eos:        {plugin: ideal_gas, gamma: 1.4}
hydro:      {plugin: sph, smoothing: adaptive, neighbours: 100}
integrator: {plugin: predictor_corrector}
