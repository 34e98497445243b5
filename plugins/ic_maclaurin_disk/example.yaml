# The paper's Maclaurin disk (ML91 sec. 10.1): 32,000 particles (radial map), 70 K, equilibrium rotation,
# molecular gas with H2 + CO cooling.
#   cloudfall run plugins/ic_maclaurin_disk/example.yaml --set initial_conditions.particles=4000
run:     {end_time: 2.0, max_steps: 200000, seed: 1, dt_max: 0.01}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/maclaurin_disk, snapshot_interval: 0.1}
initial_conditions:
  plugin: maclaurin_disk
  particles: 32000
  method: radial_map      # eq. 8.2; or rejection (eqs. 8.3-8.4): a different perturbation field
  rotation: equilibrium   # Omega = (3 pi G M / 4 R^3)^(1/2) = 1.535; or none; or given (+ omega / v_equator)
  seed: 1
  temperature: 70 K
eos:     {plugin: molecular}
hydro:   {plugin: sph}
gravity: {plugin: direct, softening_mode: smoothing_length}
cooling: {plugin: h2_co}
integrator: {plugin: predictor_corrector}
