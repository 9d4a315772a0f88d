# SPDX-License-Identifier: MIT
# Does Fig 6's maximum follow the passage width? The paper: "a local maximum when the shaking
# amplitude x_0 is approximately half of the width of the passage". The drift against the
# amplitude at a dilute (0.06) and a cooperative (0.3) fill, f = 5 Hz, standard scene, in
# cells of w = 14, 16, 18 and 20 mm, each with the depth at which a dense packing of one cell
# still holds 21 spheres (bench/calibrate_geometry.py: 26.2, 25.4, 24.4, 23.7 mm), so that
# phi/phi_c means the same in every cell. Runs up to 1200 s, so that the dilute fill
# completes its four laps (fig6's 600 s did not).
#   sawtooth-twin sweep fig6_width --out docs/reproduction/fig6_width.csv
name: fig6_width
description: drift speed against amplitude in four passage widths, f = 5 Hz
scene: standard
set:
  particles.initial_speed: 0.1
  integrator.method: verlet
  integrator.dt: 1.5e-4
zip:
  channel.passage_width: [0.014, 0.016, 0.018, 0.020]
  channel.depth: [0.0262, 0.0254, 0.0244, 0.0237]
grid:
  particles.fill: [0.06, 0.3]
  drive.amplitude: [0.0025, 0.00375, 0.005, 0.00625, 0.0075, 0.00875, 0.01, 0.01125, 0.0125,
                    0.015]
seeds: 4
run: {laps: 4, max_duration: 1200.0, check_every: 5.0, warmup: 10.0}
