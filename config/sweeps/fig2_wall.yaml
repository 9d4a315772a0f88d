# SPDX-License-Identifier: MIT
# Fig 2 of the standard scene against the wall's restitution, which the paper does not give
# (it matched its constant to a bounce on plexiglass; docs/reproduction, "Three readings"):
# e_w = 0.3, 0.5 and 0.8 at 0.1 m/s around the standard's 0.65 (fig2's reading (c)), the
# standard's spheres (e = 0.89). The same sweep as calibrate_restitution, which ran on reading
# (b)'s spheres; read with it in docs/reproduction ("The wall's calibration").
#   sawtooth-twin sweep fig2_wall --out docs/reproduction/fig2_wall.csv
name: fig2_wall
description: Fig 2 of the standard against the wall restitution (16 mm cell)
scene: standard
set:
  particles.fill: null
  particles.initial_speed: 0.1
  integrator.method: verlet
  integrator.dt: 2.0e-4
grid:
  contacts.wall.restitution: [0.3, 0.5, 0.8]
  particles.count: [1, 2, 3, 5, 8, 12, 17, 25, 36, 50, 70, 90, 126, 165, 200]
seeds: 3
run: {laps: 4, max_duration: 1600.0, check_every: 5.0, warmup: 10.0}
