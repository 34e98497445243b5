# ML91 sec. 10.1 (the 4,000-particle runs): the isothermal disk at 4,000 particles (the paper: similar to 32,000).
# Run:  cloudfall run configs/paper/maclaurin_isothermal_4k.yaml      (about 16 s on 2 idle cores; docs/reproduction.md)
# M = 1e4 Msun, R = 12.6 pc; times in tau = (R^3/GM)^(1/2) = 6.67 Myr; t_ff = 1.111 tau.
run:     {end_time: 2.4, seed: 1991}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/paper/maclaurin_isothermal_4k, snapshot_interval: 0.2, log_interval_steps: 1}
initial_conditions: {plugin: maclaurin_disk, particles: 4000, temperature: 70 K, method: radial_map, rotation: equilibrium, seed: 1991}
eos: {plugin: isothermal, temperature: 70 K, mu: 2.33}
hydro:   {plugin: sph, smoothing: global, neighbours: 50, alpha: 1.0, beta: 2.0, conduction: 0.25}
gravity: {plugin: multigrid, cells: 80000}
integrator: {plugin: predictor_corrector}
diagnostics:
  - {plugin: ml91_stability, gamma: 1.4, mu: 2.33}
  - {plugin: jeans_monitor}  # neighbours: hydro.neighbours
