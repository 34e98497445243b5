# A cold random sphere falling onto a point mass. Run from this folder after building the plugin:
#   CLOUDFALL_PLUGIN_PATH=$PWD/build cloudfall run example.yaml --output /tmp/point_mass
run: {end_time: 0.5, max_steps: 200, seed: 3}
units: {mass: 1.0e4 Msun, length: 12.6 pc}
output: {dir: out/point_mass, snapshot_interval: 0.25}
initial_conditions: {plugin: random_sphere, particles: 500, temperature: 10 K}
gravity: {plugin: point_mass, mass: 1.0, softening: 0.05}
