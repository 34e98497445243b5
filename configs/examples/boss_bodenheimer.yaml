# The Boss & Bodenheimer (1979) rotating cloud, the standard test of fragmentation (Bate & Burkert
# 1997): a uniform sphere of 1 Msun and radius 5e16 cm (rho0 = 3.82e-18 g/cm^3) in solid-body
# rotation, Omega = 7.2e-13 rad/s, at 10 K, with an m = 2 density perturbation of 10%. The gas is
# barotropic (isothermal below rho_crit, adiabatic above); the collapsing bar fragments into a
# binary whose two fragments become sink particles (docs/validation-boss-bodenheimer.md).
#   cloudfall run configs/examples/boss_bodenheimer.yaml
#   /usr/bin/python3 share/scripts/cf_project.py out/examples/boss_bodenheimer/snapshot_0036.h5 --extent 0.4
# Code units: M = 1 Msun, R = 5e16 cm, so tau = (R^3/GM)^(1/2) = 9.70e11 s = 30.8 kyr and the
# free-fall time is (pi/2) (R^3/2GM)^(1/2) = 1.1107 tau; Omega tau = 0.699.
run:     {end_time: 1.8, seed: 1979, timesteps: individual, dt_max: 0.005}
units:   {mass: 1.0 Msun, length: 5.0e16 cm}
output:  {dir: out/examples/boss_bodenheimer, snapshot_interval: 0.05}
initial_conditions: {plugin: sphere, particles: 10000, radius: 1.0, mass: 1.0, temperature: 10 K, omega: 0.6985, m2_amplitude: 0.1}
eos:     {plugin: barotropic, temperature: 10 K, mu: 2.33, rho_crit: 1.0e-13 g/cm^3, gamma: 1.4}
hydro:   {plugin: sph, smoothing: adaptive, neighbours: 50}
gravity: {plugin: tree}
sinks:   {plugin: bbp95, density_threshold: 1.0e-12 g/cm^3, accretion_radius: 5.0e14 cm}
integrator: {plugin: predictor_corrector}
