# SPDX-License-Identifier: MIT
# Are the figures' fast settings (verlet, dt = 2e-4 s) good enough away from the standard fill
# that docs/accuracy checked? Five fills of Fig 2 (dilute, its edge, the maximum, jamming)
# with the paper's gear5 at 1e-5 s; run it again with --method verlet --dt 2e-4 to compare.
# On the standard scene (reading (c)); gear5 at 1e-5 s is about half an hour of one core.
#   sawtooth-twin sweep integrator_check --out docs/reproduction/integrator_check_gear5.csv
#   sawtooth-twin sweep integrator_check --method verlet --dt 2e-4 \
#       --out docs/reproduction/integrator_check_verlet.csv
name: integrator_check
description: Fig 2 fills with the paper's integrator, for the fast setting's error
scene: standard
set:
  particles.fill: null
  particles.initial_speed: 0.1
grid:
  particles.count: [1, 5, 21, 126, 200]
seeds: 4
run: {duration: 150.0, warmup: 10.0}
