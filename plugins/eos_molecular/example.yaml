# The `molecular` EOS (ML91 sec. 3) in the paper's smooth cooling cloud (sec. 10.3): M = 1e4 Msun,
# R = 12.6 pc, 70 K, v_e = 2.2 km/s, bcc lattice of 12,912 particles, H2 + CO cooling.
#   cloudfall run plugins/eos_molecular/example.yaml --set initial_conditions.particles=2000
run:     {end_time: 3.2, max_steps: 200000, seed: 1, dt_max: 0.01}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/molecular_cloud, snapshot_interval: 0.2}
initial_conditions:
  plugin: sphere
  particles: 12912
  temperature: 70 K
  v_equator: 2.2 km/s
  lattice_offset: [0.375, 0.25, 0.0]
eos:
  plugin: molecular
  hydrogen_fraction: 0.75        # X (ML91 sec. 3)
  helium_fraction: 0.25          # Y
  ortho_para: equilibrium        # ML91 eq. 3.9; or frozen_3to1
  table_points_per_decade: 100   # T(u(T)) = T to ~1e-8
hydro:   {plugin: sph}
gravity: {plugin: direct, softening_mode: smoothing_length}
cooling: {plugin: h2_co}
integrator: {plugin: predictor_corrector}
