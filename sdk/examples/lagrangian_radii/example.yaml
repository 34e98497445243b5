# A cold random sphere collapsing under direct gravity, with its Lagrangian radii in stats.csv.
# Run from this folder after building the plugin:
#   CLOUDFALL_PLUGIN_PATH=$PWD/build cloudfall run example.yaml --output /tmp/lagrangian_radii
run: {end_time: 0.5, max_steps: 200, seed: 3, dt_max: 0.005}
units: {mass: 1.0e4 Msun, length: 12.6 pc}
output: {dir: out/lagrangian_radii, snapshot_interval: 0.25}
initial_conditions: {plugin: random_sphere, particles: 500, temperature: 10 K}
gravity: {plugin: direct, softening: 0.05}
diagnostics: {plugin: lagrangian_radii, mass_fractions: [0.1, 0.5, 0.9], length_unit: pc}
