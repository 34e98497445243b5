# The paper's smooth cloud (ML91 sec. 10.3), isothermal: M = 1e4 Msun, R = 12.6 pc, 70 K,
# v_e = 2.2 km/s, 12,912 particles on a bcc lattice.
#   cloudfall run plugins/ic_sphere/example.yaml --set initial_conditions.particles=2000
run:     {end_time: 3.5, max_steps: 200000, seed: 1, dt_max: 0.01}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/smooth_cloud, snapshot_interval: 0.25}
initial_conditions:
  plugin: sphere
  particles: 12912                  # the nearest attainable count is made and reported in the log
  lattice_offset: [0.375, 0.25, 0.0] # gives exactly 12,912; [0, 0, 0] (default) gives 12,891
  radius: 1.0                       # code units (R)
  temperature: 70 K
  v_equator: 2.2 km/s
  # background_density_ratio: 0.01  # a medium of rho0/100 at rest, 100 T, out to background_radius (2 R)
eos:     {plugin: isothermal}
hydro:   {plugin: sph}
gravity: {plugin: direct, softening_mode: smoothing_length}
integrator: {plugin: predictor_corrector}
