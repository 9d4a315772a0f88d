# SPDX-License-Identifier: MIT
# Fig 5 of the paper: distribution of the post-collision angle gamma after side-wall
# collisions at phi/phi_c = 0.047, 0.476 and 0.857 (10, 100 and 180 spheres), A = 7.5 mm,
# f = 6.4 Hz, under the three readings of Table I; the paper quotes the fraction above 90 deg:
# > 60 %, 58 %, 49 %, and its caption the window 90-198 deg of the signed scale. Runs stop at
# four laps or 300 s (cut from 600 s for the shared machine's time: the shares' standard
# errors stay near 0.1 points; the jamming fill never does its laps at either cap).
#   sawtooth-twin sweep fig5 --out docs/reproduction/fig5.csv
name: fig5
description: post-collision angle distribution, A = 7.5 mm, f = 6.4 Hz
scenes: [paper_table1, table1_wall_decade, standard]
set:
  particles.initial_speed: 0.1
  drive.frequency: 6.4
  integrator.method: verlet
  integrator.dt: 2.0e-4
grid:
  particles.fill: [0.047, 0.476, 0.857]
seeds: 4
run: {laps: 4, max_duration: 300.0, check_every: 5.0, warmup: 10.0}
