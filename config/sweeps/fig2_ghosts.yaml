# SPDX-License-Identifier: MIT
# What makes Fig 2's dilute drift grow with the fill: the dilute fills of fig2 in the standard
# scene with the sphere-sphere contact removed (contacts.particle: null), so that the spheres
# pass through each other and each drifts as a lone sphere would. If this curve is flat where
# fig2's rises, the rise comes from the collisions between spheres (the paper: in the dilute
# regime "particle-particle collisions are rare"). Seeds and run length as fig2's.
#   sawtooth-twin sweep fig2_ghosts --out docs/reproduction/fig2_ghosts.csv
name: fig2_ghosts
description: dilute drift against fill without sphere-sphere contacts, A = 7.5 mm, f = 5 Hz
scene: standard
set:
  contacts.particle: null
  particles.fill: null
  particles.initial_speed: 0.1
  integrator.method: verlet
  integrator.dt: 2.0e-4
grid:
  particles.count: [1, 2, 3, 5, 8, 12, 17]
seeds: 4
run: {laps: 4, max_duration: 1600.0, check_every: 5.0, warmup: 10.0}
