# ML91 sec. 10.3, Figs. 7 and 8 (upper): the standard cloud on a bcc lattice, isothermal: differentially rotating disk, half-thickness 0.07, no fragmentation; Omega ~ 0.5/r beyond 0.5.
# Run:  cloudfall run configs/paper/smooth_sphere_isothermal.yaml      (about 17 s on 2 idle cores; docs/reproduction.md)
# M = 1e4 Msun, R = 12.6 pc; times in tau = (R^3/GM)^(1/2) = 6.67 Myr; t_ff = 1.111 tau.
run:     {end_time: 3.44, seed: 1991}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/paper/smooth_sphere_isothermal, snapshot_interval: 0.2, log_interval_steps: 1}
initial_conditions: {plugin: sphere, particles: 12912, temperature: 70 K, v_equator: 2.2 km/s, lattice_offset: [0.375, 0.25, 0]}
eos: {plugin: isothermal, temperature: 70 K, mu: 2.33}
hydro:   {plugin: sph, smoothing: global, neighbours: 50, alpha: 1.0, beta: 2.0, conduction: 0.25}
gravity: {plugin: multigrid, cells: 80000}
integrator: {plugin: predictor_corrector}
diagnostics:
  - {plugin: ml91_stability, gamma: 1.4, mu: 2.33}
  - {plugin: jeans_monitor}  # neighbours: hydro.neighbours
