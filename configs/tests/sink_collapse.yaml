# A cold, slightly rotating cloud with an m = 2 perturbation that collapses in one free-fall time;
# a sink particle forms at the centre (t ~ 1.19) and accretes. Direct gravity and global steps, so
# that mass, momentum and angular momentum (with the sinks' spin) are conserved to round-off through
# creation and accretion (tests/validation/test_sinks.cpp).
run: {end_time: 1.25, seed: 5, dt_max: 0.02}
units: {mass: 1.0 Msun, length: 5.0e16 cm}
output: {dir: out/tests/sink_collapse, snapshot_interval: 0.25}
initial_conditions: {plugin: sphere, particles: 800, temperature: 5 K, omega: 0.2, m2_amplitude: 0.2}
eos: {plugin: barotropic, temperature: 5 K, rho_crit: 1.0e-14 g/cm^3}
hydro: {plugin: sph, smoothing: adaptive, neighbours: 40}
gravity: {plugin: direct, softening_mode: smoothing_length}
sinks: {plugin: bbp95, density_threshold: 1.0e-14 g/cm^3, accretion_radius: 1.0e15 cm}
