# SPDX-License-Identifier: MIT
# Fig 5's shares against the wall's restitution, which the paper does not give (it matched its
# constant to a bounce on plexiglass; no measured steel-on-PMMA value was found): the standard
# scene at Fig 5's dilute and cooperative fills with e_w = 0.5, 0.8 and 0.9 at 0.1 m/s around the
# standard's 0.65 (fig5's reading (c)). Same drive, integrator, seeds and run length as fig5.
#   sawtooth-twin sweep fig5_wall --out docs/reproduction/fig5_wall.csv
name: fig5_wall
description: post-collision angle distribution against the wall restitution, A = 7.5 mm, f = 6.4 Hz
scene: standard
set:
  particles.initial_speed: 0.1
  drive.frequency: 6.4
  integrator.method: verlet
  integrator.dt: 2.0e-4
grid:
  contacts.wall.restitution: [0.5, 0.8, 0.9]
  particles.fill: [0.047, 0.476]
seeds: 4
run: {laps: 4, max_duration: 300.0, check_every: 5.0, warmup: 10.0}
