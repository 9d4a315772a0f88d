# SPDX-License-Identifier: MIT
# What makes the drift still rise with the fill at d/L = 0.5 in Fig 7: the standard scene's
# shifted channel with the sphere-sphere contacts switched off (the spheres pass through each
# other), as fig2_ghosts does for Fig 2's dilute regime. Same drive, integrator, counts, seeds
# and run length as fig7.
#   sawtooth-twin sweep fig7_ghosts --out docs/reproduction/fig7_ghosts.csv
name: fig7_ghosts
description: drift speed at d/L = 0.5 without sphere-sphere contacts, A = 7.5 mm, f = 5 Hz
scene: standard
set:
  contacts.particle: null
  channel.shift: 0.5
  particles.fill: null
  particles.initial_speed: 0.1
  integrator.method: verlet
  integrator.dt: 2.0e-4
grid:
  particles.count: [2, 5, 10, 21, 42, 84, 126]
seeds: 4
run: {laps: 4, max_duration: 1600.0, check_every: 5.0, warmup: 10.0}
