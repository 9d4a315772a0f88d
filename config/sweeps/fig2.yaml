# SPDX-License-Identifier: MIT
# Fig 2 of the paper: drift speed against phi/phi_c at A = 7.5 mm, f = 5 Hz, under the three
# readings of Table I (docs/reproduction, "Three readings"): paper_table1 (literally),
# table1_wall_decade (the wall's damping a decade lower), standard (both a decade lower).
# phi/phi_c = spheres per cell / 21, so the grid is the sphere count of the 10-cell channel
# (210 = full packing): 19 fills from 1/210 = 0.005 to 1, four seeds each. Every run goes
# until the average sphere has done four laps, as the paper's runs, or 1600 s at most.
# Fig 8 (mean collision duration) and the kinetic energy are read from the same runs.
#   sawtooth-twin sweep fig2 --out docs/reproduction/fig2.csv
name: fig2
description: drift speed, collision duration and kinetic energy against fill, A = 7.5 mm, f = 5 Hz
scenes: [paper_table1, table1_wall_decade, standard]
set:
  particles.fill: null
  particles.initial_speed: 0.1      # spheres start rolling in random directions (see README)
  integrator.method: verlet         # docs/accuracy: drift within 2 % of gear5 at 1e-5 s
  integrator.dt: 2.0e-4
grid:
  particles.count: [1, 2, 3, 5, 8, 12, 17, 25, 36, 50, 70, 90, 110, 126, 145, 165, 185, 200, 210]
seeds: 4
run: {laps: 4, max_duration: 1600.0, check_every: 5.0, warmup: 10.0}
