# ML91 sec. 10.4, Fig. 13: the standard cloud from random positions (14% density noise), isothermal: differentially rotating disk, rho_max/rho_0 ~ 40 near 4 t_ff, no fragmentation.
# Run:  cloudfall run configs/paper/perturbed_sphere_isothermal.yaml      (about 36 s on 2 idle cores; docs/reproduction.md)
# M = 1e4 Msun, R = 12.6 pc; times in tau = (R^3/GM)^(1/2) = 6.67 Myr; t_ff = 1.111 tau.
run:     {end_time: 4.44, seed: 1991}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/paper/perturbed_sphere_isothermal, snapshot_interval: 0.2, log_interval_steps: 1}
initial_conditions: {plugin: random_sphere, particles: 12912, temperature: 70 K, v_equator: 2.2 km/s, seed: 104}
eos: {plugin: isothermal, temperature: 70 K, mu: 2.33}
hydro:   {plugin: sph, smoothing: global, neighbours: 50, alpha: 1.0, beta: 2.0, conduction: 0.25}
gravity: {plugin: multigrid, cells: 80000}
integrator: {plugin: predictor_corrector}
diagnostics:
  - {plugin: ml91_stability, gamma: 1.4, mu: 2.33}
  - {plugin: jeans_monitor}  # neighbours: hydro.neighbours
