# SPDX-License-Identifier: MIT
# What sets Fig 6's maximum, if not the passage width (fig6_width): the same amplitude sweep
# in the standard 16 mm cell at 4 and 6.4 Hz (fig6_width has 5 Hz). A maximum at a fixed
# amplitude is set by the geometry of the motion; one at a fixed A f by the plate's speed,
# at a fixed A f^2 by its acceleration. Above A (2 pi f)^2 = (7/2) mu_s g (10.6 mm at 6.4 Hz)
# the spheres slide.
#   sawtooth-twin sweep fig6_frequency --out docs/reproduction/fig6_frequency.csv
name: fig6_frequency
description: drift speed against amplitude at 4 and 6.4 Hz, 16 mm cell
scene: standard
set:
  particles.initial_speed: 0.1
  integrator.method: verlet
  integrator.dt: 1.5e-4
grid:
  drive.frequency: [4.0, 6.4]
  particles.fill: [0.06, 0.3]
  drive.amplitude: [0.0025, 0.00375, 0.005, 0.00625, 0.0075, 0.00875, 0.01, 0.01125, 0.0125,
                    0.015]
seeds: 4
run: {laps: 4, max_duration: 1200.0, check_every: 5.0, warmup: 10.0}
