# The `h2_co` cooling (ML91 secs. 4-5) with the `molecular` EOS: the paper's smooth cooling cloud
# (sec. 10.3; M = 1e4 Msun, R = 12.6 pc, 70 K, v_e = 2.2 km/s). Every cooling key is shown with
# its default.
#   cloudfall run plugins/cooling_h2_co/example.yaml --set initial_conditions.particles=2000
run:     {end_time: 3.2, max_steps: 200000, seed: 1, dt_max: 0.01}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/h2_co_cloud, snapshot_interval: 0.2}
initial_conditions:
  plugin: sphere
  particles: 12912
  temperature: 70 K
  v_equator: 2.2 km/s
  lattice_offset: [0.375, 0.25, 0.0]
eos:     {plugin: molecular}
hydro:   {plugin: sph}
gravity: {plugin: direct, softening_mode: smoothing_length}
cooling:
  plugin: h2_co
  co_abundance: 8.5e-5           # n(CO)/n_tot (eq. 4.1)
  co_ncr_exponent: 0.5           # n_cr(CO) ∝ T3^0.5 (eq. 4.3); 0.75 McKee et al. 1982
  h2_lte_exponent: 3.0           # exp[-(0.13/T3)^3] (HM79 via codes); 2 = ML91 OCR
  delta_e31_in_e1: 10            # E3 - E1 = 10 E1 (physical); 11 = literal reading
  co: true
  h2_h: true
  h2_h2: true
  cosmic_rays: false             # docs/physics/cooling.md §7
  cr_coefficient: 6.4e-28        # erg/s per H2
  T_cutoff: 5 K                  # Lambda = 0 at and below
  T_cutoff_h2: 50 K              # H2 terms = 0 below
  hydrogen_fraction: 0.75        # must match the EOS
  helium_fraction: 0.25
  stop_rule: step_relative       # paper = ML91 eq. 5.2 (over-cools short steps by ~10%, README)
  scheme: tr_bdf2                # TR-BDF2 sub-steps (2nd order, L-stable); backward_euler = eq. 5.1
  substep_cooling_times: 0.2     # sub-steps of 0.2 t_cool (backward_euler + 0: one solve, ML91)
  max_substeps: 256
  relative_tolerance: 1.0e-3
  T_floor: 1 K
  T_ceiling: 1.0e5 K
  table_points_per_decade: 50
  dt_cooling_factor: 0.0         # 0: the cooling does not limit the step (ML91)
integrator: {plugin: predictor_corrector}
