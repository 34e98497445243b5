# A Sod shock tube from two lattice sections (applied in order): left rho = 1, P = 1; right rho = 1/8,
# P = 0.1; gamma = 1.4, so u = P / ((gamma - 1) rho) = 2.5 and 2.0 (code units). Equal particle masses:
# the spacings are in the ratio (1/8)^(-1/3) = 2. Periodic across the tube (y, z), open along x.
# 16,384 + 2,048 particles.
#   cloudfall run plugins/ic_lattice/example.yaml
run:     {end_time: 0.2, max_steps: 100000, seed: 1, dt_max: 0.001}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/sod, snapshot_interval: 0.05}
initial_conditions:
  - plugin: lattice
    type: bcc
    box_min: [-1.0, 0.0, 0.0]
    box_max: [0.0, 0.0625, 0.0625]
    spacing: 0.0078125          # 1/128
    density: 1.0
    internal_energy: 2.5
    periodic: yz
  - plugin: lattice
    type: bcc
    box_min: [0.0, 0.0, 0.0]
    box_max: [1.0, 0.0625, 0.0625]
    spacing: 0.015625           # 1/64
    density: 0.125
    internal_energy: 2.0
    periodic: yz
eos:     {plugin: ideal_gas, gamma: 1.4}
hydro:   {plugin: sph}
integrator: {plugin: predictor_corrector}
