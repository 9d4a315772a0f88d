# SPDX-License-Identifier: MIT
# Is Fig 5's dilute share set by collisions between spheres? fig5's standard runs at the
# dilute and cooperative fills with the sphere-sphere contact removed (contacts.particle:
# null): every sphere meets only the walls, as a lone sphere does. Same drive, integrator,
# seeds and run length as fig5. Read with fig5_wall in docs/reproduction (Fig 5).
#   sawtooth-twin sweep fig5_ghosts --out docs/reproduction/fig5_ghosts.csv
name: fig5_ghosts
description: post-collision angle distribution without sphere-sphere contacts, A = 7.5 mm, f = 6.4 Hz
scene: standard
set:
  contacts.particle: null
  particles.initial_speed: 0.1
  drive.frequency: 6.4
  integrator.method: verlet
  integrator.dt: 2.0e-4
grid:
  particles.fill: [0.047, 0.476]
seeds: 4
run: {laps: 4, max_duration: 300.0, check_every: 5.0, warmup: 10.0}
