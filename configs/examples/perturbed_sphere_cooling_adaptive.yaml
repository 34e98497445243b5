# ML91's perturbed cooling sphere (configs/paper/perturbed_sphere_cooling.yaml) with the modern
# choices: adaptive smoothing on the tree, tree gravity with adaptive softening, and individual
# time steps (docs/timesteps.md). It ends at t = 1.69: with adaptive h nothing stops the densest
# knot's collapse (rho_max 7e3 at t = 1.69, 1e9 by 1.6986, steps of 1e-6), which needs sink
# particles. scripts/bench-timesteps runs it with run.timesteps=individual and =global and compares
# (docs/benchmarks.md, "Individual time steps"). About 35 s on 2 cores.
run:     {end_time: 1.69, seed: 1991, timesteps: individual, dt_max: 0.1}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/examples/perturbed_sphere_cooling_adaptive, snapshot_interval: 0.1}
initial_conditions: {plugin: random_sphere, particles: 12912, temperature: 70 K, v_equator: 2.2 km/s, seed: 104}
eos: {plugin: molecular}
cooling: {plugin: h2_co}
hydro:   {plugin: sph, smoothing: adaptive, neighbours: 50, alpha: 1.0, beta: 2.0, conduction: 0.25}
gravity: {plugin: tree}
integrator: {plugin: predictor_corrector}
