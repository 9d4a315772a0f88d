# SPDX-License-Identifier: MIT
# The stuck orbit under Table I's literal wall damping (scene paper_table1): packing only ties
# the tooth depth to the width (21 spheres per cell: bench/calibrate_geometry.py gives
# h = 25.4 mm at w = 16 mm and h = 23.7 mm at w = 20 mm); with e_w = 0.09 a lone sphere in the
# 16 mm cell locks into an orbit that does not drift, in the 20 mm cell it drifts.
# 1 to 10 spheres of 210, A = 7.5 mm, f = 5 Hz, four seeds, observed from 100 s to 300 s
# (after the start-up transient).
#   sawtooth-twin sweep calibrate_width --out docs/reproduction/calibrate_width.csv
name: calibrate_width
description: dilute drift for the two calibrated cells (w = 16 mm and w = 20 mm)
scene: paper_table1
set:
  particles.fill: null
  particles.initial_speed: 0.1
  integrator.method: verlet
  integrator.dt: 2.0e-4
zip:
  channel.passage_width: [0.016, 0.020]
  channel.depth: [0.0254, 0.0237]
grid:
  particles.count: [1, 2, 3, 5, 10]
seeds: 4
run: {duration: 300.0, warmup: 100.0}
