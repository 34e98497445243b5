# ML91 sec. 10.1, Figs. 2 and 3 (right): the same disk and perturbation field (same seed), isothermal at 70 K: fewer, weaker fragments nearer the centre; equivalent maximum densities about 3 times later.
# Run:  cloudfall run configs/paper/maclaurin_isothermal_32k.yaml      (about 33 s on 2 idle cores; docs/reproduction.md)
# M = 1e4 Msun, R = 12.6 pc; times in tau = (R^3/GM)^(1/2) = 6.67 Myr; t_ff = 1.111 tau.
run:     {end_time: 2.4, seed: 1991}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/paper/maclaurin_isothermal_32k, snapshot_interval: 0.2, log_interval_steps: 1}
initial_conditions: {plugin: maclaurin_disk, particles: 32000, temperature: 70 K, method: radial_map, rotation: equilibrium, seed: 1991}
eos: {plugin: isothermal, temperature: 70 K, mu: 2.33}
hydro:   {plugin: sph, smoothing: global, neighbours: 50, alpha: 1.0, beta: 2.0, conduction: 0.25}
gravity: {plugin: multigrid, cells: 80000}
integrator: {plugin: predictor_corrector}
diagnostics:
  - {plugin: ml91_stability, gamma: 1.4, mu: 2.33}
  - {plugin: jeans_monitor}  # neighbours: hydro.neighbours
