# SPDX-License-Identifier: MIT
# The dilute regime against the wall restitution, finely: 1, 3 and 8 spheres (phi/phi_c =
# 0.005, 0.014, 0.038) in the standard 16 mm cell for e_w from 0.3 to 0.85 at 0.1 m/s. At some
# e_w a lone sphere locks into a wall orbit that does not drift (as under Table I's literal
# wall); docs/reproduction shows where. On the standard scene (its spheres: e = 0.89); the
# run of issue 27 before it was on reading (b), table1_wall_decade (Table I's spheres).
#   sawtooth-twin sweep calibrate_dilute --out docs/reproduction/calibrate_dilute.csv
name: calibrate_dilute
description: dilute drift against the wall restitution (16 mm cell)
scene: standard
set:
  particles.fill: null
  particles.initial_speed: 0.1
  integrator.method: verlet
  integrator.dt: 2.0e-4
grid:
  contacts.wall.restitution: [0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85]
  particles.count: [1, 3, 8]
seeds: 3
run: {duration: 400.0, warmup: 100.0}
