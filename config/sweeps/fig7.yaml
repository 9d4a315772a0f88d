# SPDX-License-Identifier: MIT
# Fig 7 of the paper: shifting one side wall by d/L against the other, at A = 7.5 mm, f = 5 Hz,
# over the dilute and cooperative fills (2 to 126 spheres of 210), under the three readings of
# Table I. The paper: d/L -> 0.5 raises the drift about tenfold and removes the
# dilute/cooperative distinction. The cap is Fig 2's, 1600 s, so that the slow unshifted
# channel completes its four laps too.
#   sawtooth-twin sweep fig7 --out docs/reproduction/fig7.csv
name: fig7
description: drift speed against wall shift d/L and fill, A = 7.5 mm, f = 5 Hz
scenes: [paper_table1, table1_wall_decade, standard]
set:
  particles.fill: null
  particles.initial_speed: 0.1
  integrator.method: verlet
  integrator.dt: 2.0e-4
grid:
  channel.shift: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
  particles.count: [2, 5, 10, 21, 42, 84, 126]
seeds: 4
run: {laps: 4, max_duration: 1600.0, check_every: 5.0, warmup: 10.0}
