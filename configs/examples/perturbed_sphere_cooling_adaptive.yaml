# ML91's perturbed cooling sphere (configs/paper/perturbed_sphere_cooling.yaml) with the modern
# choices: adaptive smoothing on the tree, tree gravity with adaptive softening, and individual
# time steps (docs/timesteps.md). The benchmark of issue 12 runs it to t = 2.5 with
# run.timesteps=individual and =global and compares (docs/benchmarks.md, "Individual time steps").
run:     {end_time: 2.5, seed: 1991, timesteps: individual, dt_max: 0.1}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/examples/perturbed_sphere_cooling_adaptive, snapshot_interval: 0.1}
initial_conditions: {plugin: random_sphere, particles: 12912, temperature: 70 K, v_equator: 2.2 km/s, seed: 104}
eos: {plugin: molecular}
cooling: {plugin: h2_co}
hydro:   {plugin: sph, smoothing: adaptive, neighbours: 50, alpha: 1.0, beta: 2.0, conduction: 0.25}
gravity: {plugin: tree}
integrator: {plugin: predictor_corrector}
