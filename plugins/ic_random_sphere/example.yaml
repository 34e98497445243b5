# The paper's perturbed cloud (ML91 sec. 10.2): 6,912 random particles, 65 K, v_e = 1.7 km/s, isothermal.
#   cloudfall run plugins/ic_random_sphere/example.yaml
run:     {end_time: 2.7, max_steps: 200000, seed: 1, dt_max: 0.01}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/random_cloud, snapshot_interval: 0.25}
initial_conditions:
  plugin: random_sphere
  particles: 6912
  seed: 1            # defaults to run.seed; the same seed gives the same particles
  radius: 1.0        # code units (R)
  temperature: 65 K
  v_equator: 1.7 km/s
eos:     {plugin: isothermal}
hydro:   {plugin: sph}
gravity: {plugin: direct, softening_mode: smoothing_length}
integrator: {plugin: predictor_corrector}
