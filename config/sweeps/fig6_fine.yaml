# SPDX-License-Identifier: MIT
# Where Fig 6's maxima lie: the drift against amplitude on a finer amplitude grid than fig6's,
# at the dilute fill and three jamming fills, with runs twice as long as fig6's cap (the
# paper: a local maximum near A = w/2 = 8 mm at every fill). Read with fig6 in
# docs/reproduction. On the standard scene; the run of issue 27 before it was on reading (b),
# table1_wall_decade.
#   sawtooth-twin sweep fig6_fine --out docs/reproduction/fig6_fine.csv
name: fig6_fine
description: drift speed against amplitude, finer grid, dilute and jamming fills, f = 5 Hz
scene: standard
set:
  particles.initial_speed: 0.1
  integrator.method: verlet
  integrator.dt: 1.5e-4
grid:
  particles.fill: [0.06, 0.7, 0.8, 0.9]
  drive.amplitude: [0.0025, 0.00375, 0.005, 0.00625, 0.0075, 0.00875, 0.01, 0.0125, 0.015]
seeds: 3
run: {laps: 4, max_duration: 1200.0, check_every: 5.0, warmup: 10.0}
