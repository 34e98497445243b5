# Validation (tests/validation/test_multigrid_e2e.cpp, issue 5): gravitational accelerations on a
# Maclaurin disk (ML91 eq. 8.2, 25,000 particles, the paper's disk) from the default multigrid
# (80,000 cells: H = 0.037 R) against direct summation, written by the initial snapshot
# (max_steps 0; gravity only, so Acceleration is the gravitational one). The direct runs are this
# file with  --set gravity.plugin=direct --set gravity.softening=EPS,  EPS = H (the grid's
# resolution) and 0.005 (the granular N-body force of the random particles).
run:     {end_time: 1.0, max_steps: 0, seed: 1991}
units:   {mass: 1.0e4 Msun, length: 12.6 pc}
output:  {dir: out/maclaurin_disk_forces, snapshot_interval: 0}
initial_conditions: {plugin: maclaurin_disk, particles: 25000, temperature: 70 K, method: radial_map, rotation: equilibrium, seed: 1991}
gravity: {plugin: multigrid}
