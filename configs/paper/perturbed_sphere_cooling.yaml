# ML91 sec. 10.4, Fig. 14: the perturbed standard cloud with cooling: dense filaments and knots, T ~ 5 K, rho_max rising fast from t ~ 2.5 to ~2800 by t = 2.8.
# Run:  cloudfall run configs/paper/perturbed_sphere_cooling.yaml      (about 45 s on 2 idle cores; docs/reproduction.md)
# M = 1e4 Msun, R = 12.6 pc; times in tau = (R^3/GM)^(1/2) = 6.67 Myr; t_ff = 1.111 tau.
run:     {end_time: 2.8, seed: 1991}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/paper/perturbed_sphere_cooling, snapshot_interval: 0.1, log_interval_steps: 1}
initial_conditions: {plugin: random_sphere, particles: 12912, temperature: 70 K, v_equator: 2.2 km/s, seed: 104}
eos: {plugin: molecular}
cooling: {plugin: h2_co}
hydro:   {plugin: sph, smoothing: global, neighbours: 50, alpha: 1.0, beta: 2.0, conduction: 0.25}
gravity: {plugin: multigrid, cells: 80000}
integrator: {plugin: predictor_corrector}
diagnostics:
  - {plugin: ml91_stability, gamma: 1.4, mu: 2.33}
  - {plugin: jeans_monitor}  # neighbours: hydro.neighbours
