# SPDX-License-Identifier: MIT
# Fig 6 of the paper: drift speed against the shaking amplitude at f = 5 Hz for three fills,
# under the three readings of Table I. The paper names no fills; we take one per regime (0.06
# dilute, 0.3 cooperative, 0.8 jamming). The passage is 16 mm wide, so half of it is A = 8 mm;
# above 17.4 mm the plate's acceleration exceeds (7/2) mu_s g and the spheres slide. Whether
# the maximum follows the passage width: fig6_width.
#   sawtooth-twin sweep fig6 --out docs/reproduction/fig6.csv
name: fig6
description: drift speed against amplitude for three fills, f = 5 Hz
scenes: [paper_table1, table1_wall_decade, standard]
set:
  particles.initial_speed: 0.1
  integrator.method: verlet
  integrator.dt: 1.5e-4            # Table I's literal wall damping needs it at 17.5-20 mm
grid:
  particles.fill: [0.06, 0.3, 0.8]
  drive.amplitude: [0.0025, 0.005, 0.0075, 0.01, 0.0125, 0.015, 0.0175, 0.02]
seeds: 4
run: {laps: 4, max_duration: 600.0, check_every: 5.0, warmup: 10.0}
