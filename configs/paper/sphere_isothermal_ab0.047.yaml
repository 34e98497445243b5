# ML91 sec. 10.2, Figs. 4, 5 (upper) and 6: random sphere, alpha*beta = 0.047: flattened disk, non-axisymmetric dense inner disk at tau = 1.92, ring mode, clumps by tau = 2.16-2.66.
# Run:  cloudfall run configs/paper/sphere_isothermal_ab0.047.yaml      (about 24 s on 2 idle cores; docs/reproduction.md)
# M = 1e4 Msun, R = 12.6 pc; times in tau = (R^3/GM)^(1/2) = 6.67 Myr; t_ff = 1.111 tau.
run:     {end_time: 2.66, seed: 1991}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/paper/sphere_isothermal_ab0.047, snapshot_interval: 0.1, log_interval_steps: 1}
initial_conditions: {plugin: random_sphere, particles: 6912, temperature: 65 K, v_equator: 1.7 km/s, seed: 47}
eos: {plugin: isothermal, temperature: 65 K, mu: 2.33}
hydro:   {plugin: sph, smoothing: global, neighbours: 50, alpha: 1.0, beta: 2.0, conduction: 0.25}
gravity: {plugin: multigrid, cells: 80000}
integrator: {plugin: predictor_corrector}
diagnostics:
  - {plugin: ml91_stability, gamma: 1.4, mu: 2.33}
  - {plugin: jeans_monitor}  # neighbours: hydro.neighbours
