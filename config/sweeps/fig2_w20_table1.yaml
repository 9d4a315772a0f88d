# SPDX-License-Identifier: MIT
# Fig 2 in the 20 mm cell (depth 23.7 mm) with Table I read literally: the twin's standard
# before the wall was calibrated by restitution (the wider passage had compensated the
# literal wall damping's stuck orbit). Kept for comparison in docs/reproduction.
#   sawtooth-twin sweep fig2_w20_table1 --out docs/reproduction/fig2_w20_table1.csv
name: fig2_w20_table1
description: drift speed against fill, 20 mm cell, Table I read literally, A = 7.5 mm, f = 5 Hz
scene: paper_table1
set:
  channel.passage_width: 0.020
  channel.depth: 0.0237
  particles.fill: null
  particles.initial_speed: 0.1
  integrator.method: verlet
  integrator.dt: 2.0e-4
grid:
  particles.count: [1, 2, 3, 5, 8, 12, 17, 25, 36, 50, 70, 90, 110, 126, 145, 165, 185, 200, 210]
seeds: 3
run: {laps: 4, max_duration: 1600.0, check_every: 5.0, warmup: 10.0}
