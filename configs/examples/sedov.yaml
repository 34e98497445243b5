# The Sedov-Taylor point blast in 3D (the validation run):  cloudfall run configs/examples/sedov.yaml
# Uniform gas, rho = 1, u = 1e-4 (cold: P0 is 1e-5 of the post-shock pressure at t = 0.03), on a
# cubic lattice of spacing 1/24 filling [-0.5, 0.5]^3 (13,824 particles, open box); E = 1 given to
# the 8 particles of the central cell (u = E / (8 m) = 1728). The lattice is assembled from seven
# boxes (six slabs around the hot centre cube) with the same spacing, so it is seamless.
# Self-similar shock radius R = 1.15167 (E t^2 / rho)^(1/5) (gamma = 5/3): 0.283 at t = 0.03.
run:     {end_time: 0.03, seed: 1}
output:  {dir: out/sedov, snapshot_interval: 0.005}
initial_conditions:
  - {plugin: lattice, spacing: 0.041666666666666664, density: 1.0, internal_energy: 1.0e-4,
     box_min: [-0.5, -0.5, -0.5], box_max: [-0.041666666666666664, 0.5, 0.5]}
  - {plugin: lattice, spacing: 0.041666666666666664, density: 1.0, internal_energy: 1.0e-4,
     box_min: [0.041666666666666664, -0.5, -0.5], box_max: [0.5, 0.5, 0.5]}
  - {plugin: lattice, spacing: 0.041666666666666664, density: 1.0, internal_energy: 1.0e-4,
     box_min: [-0.041666666666666664, -0.5, -0.5], box_max: [0.041666666666666664, -0.041666666666666664, 0.5]}
  - {plugin: lattice, spacing: 0.041666666666666664, density: 1.0, internal_energy: 1.0e-4,
     box_min: [-0.041666666666666664, 0.041666666666666664, -0.5], box_max: [0.041666666666666664, 0.5, 0.5]}
  - {plugin: lattice, spacing: 0.041666666666666664, density: 1.0, internal_energy: 1.0e-4,
     box_min: [-0.041666666666666664, -0.041666666666666664, -0.5], box_max: [0.041666666666666664, 0.041666666666666664, -0.041666666666666664]}
  - {plugin: lattice, spacing: 0.041666666666666664, density: 1.0, internal_energy: 1.0e-4,
     box_min: [-0.041666666666666664, -0.041666666666666664, 0.041666666666666664], box_max: [0.041666666666666664, 0.041666666666666664, 0.5]}
  - {plugin: lattice, spacing: 0.041666666666666664, density: 1.0, internal_energy: 1728.0,
     box_min: [-0.041666666666666664, -0.041666666666666664, -0.041666666666666664], box_max: [0.041666666666666664, 0.041666666666666664, 0.041666666666666664]}
eos:        {plugin: ideal_gas, gamma: 1.6666666666666667}
hydro:      {plugin: sph, smoothing: global, neighbours: 50}
integrator: {plugin: predictor_corrector}
