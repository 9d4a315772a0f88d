# SPDX-License-Identifier: MIT
# The calibration's sensitivity to the wall (docs/reproduction): Fig 2's dilute slope,
# cooperative exponent and maximum against the wall restitution e_w at 0.1 m/s in the
# standard 16 mm cell, with Table I's spheres (reading (b), table1_wall_decade, on which
# the wall was calibrated). e_w = 0.65 and Table I read literally (e_w = 0.09) are fig2's
# readings (b) and (a); the cell and the spheres' restitution: calibrate_others.
#   sawtooth-twin sweep calibrate_restitution --out docs/reproduction/calibrate_restitution.csv
name: calibrate_restitution
description: Fig 2 against the wall restitution (16 mm cell)
scene: table1_wall_decade
set:
  particles.fill: null
  particles.initial_speed: 0.1
  integrator.method: verlet
  integrator.dt: 2.0e-4
grid:
  contacts.wall.restitution: [0.3, 0.5, 0.8]
  particles.count: [1, 2, 3, 5, 8, 12, 17, 25, 36, 50, 70, 90, 126, 165, 200]
seeds: 3
run: {laps: 4, max_duration: 1600.0, check_every: 5.0, warmup: 10.0}
