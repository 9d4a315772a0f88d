# SPDX-License-Identifier: MIT
# The paper's dilute-regime claim: a finite drift remains without dissipation
# (gamma_n = gamma_nw = 0, scene no_damping), beside the three readings of Table I. 1 to 10
# spheres of 210, A = 7.5 mm, f = 5 Hz, four seeds, 300 s.
#   sawtooth-twin sweep undamped --out docs/reproduction/undamped.csv
name: undamped
description: dilute drift with and without contact damping, A = 7.5 mm, f = 5 Hz
scenes: [paper_table1, table1_wall_decade, standard, no_damping]
set:
  particles.fill: null
  particles.initial_speed: 0.1
  integrator.method: verlet
  integrator.dt: 2.0e-4
grid:
  particles.count: [1, 2, 5, 10]
seeds: 4
run: {duration: 300.0, warmup: 10.0}
