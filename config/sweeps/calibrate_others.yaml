# SPDX-License-Identifier: MIT
# The calibration's other two candidates at the calibrated wall (e_w = 0.65 at 0.1 m/s): the
# 20 mm cell (depth 23.7 mm, 21 spheres per cell too; the twin's cell before the wall was
# calibrated) with Table I's spheres, and the 16 mm cell with steel-on-steel spheres
# (e = 0.9 at 0.1 m/s instead of Table I's 0.38; the standard's spheres have 0.89).
# Compared with fig2's reading (b), table1_wall_decade, on which these ran.
#   sawtooth-twin sweep calibrate_others --out docs/reproduction/calibrate_others.csv
name: calibrate_others
description: Fig 2 in the 20 mm cell, and with elastic spheres, at the calibrated wall
scene: table1_wall_decade
set:
  particles.fill: null
  particles.initial_speed: 0.1
  integrator.method: verlet
  integrator.dt: 2.0e-4
zip:
  channel.passage_width: [0.020, 0.016]
  channel.depth: [0.0237, 0.0254]
  contacts.particle.gamma_n: [5.0e3, null]
  contacts.particle.restitution: [null, 0.9]
  contacts.particle.at_speed: [null, 0.1]
grid:
  particles.count: [1, 2, 3, 5, 8, 12, 17, 25, 36, 50, 70, 90, 126, 165, 200]
seeds: 3
run: {laps: 4, max_duration: 1600.0, check_every: 5.0, warmup: 10.0}
