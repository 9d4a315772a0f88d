# SPDX-License-Identifier: MIT
# Fig 4 of the paper: drift speed against the short-face angle alpha, from a sawtooth
# (alpha = 0) to symmetric triangles (alpha = beta = 72 deg), at A = 7.5 mm, f = 6.4 Hz, under
# the three readings of Table I. The paper gives no fill; we take phi/phi_c = 0.476, its Fig 5
# cooperative example. The tooth depth stays 25.4 mm, so the cell grows with alpha
# (L = h (tan beta + tan alpha)) and the fill is set from each cell's own capacity.
#   sawtooth-twin sweep fig4 --out docs/reproduction/fig4.csv
name: fig4
description: drift speed against alpha, A = 7.5 mm, f = 6.4 Hz, phi/phi_c = 0.476
scenes: [paper_table1, table1_wall_decade, standard]
set:
  particles.fill: 0.476
  particles.initial_speed: 0.1
  drive.frequency: 6.4
  integrator.method: verlet         # the fast setting's 2.66e-4 s is past the 6.4 Hz limit
  integrator.dt: 2.0e-4
grid:
  channel.alpha_deg: [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 66.0, 72.0]
seeds: 4
run: {laps: 4, max_duration: 400.0, check_every: 5.0, warmup: 10.0}
