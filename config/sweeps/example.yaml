# SPDX-License-Identifier: MIT
# A small sweep: the standard scene at two fills and two drive frequencies, two seeds each,
# 5 s per run of which the first second is left out of the observables (8 runs).
#   sawtooth-twin sweep config/sweeps/example.yaml --out example.csv
# The schema is documented in config/sweeps/README.md (and sawtooth_twin/sweep.py).
name: example
description: drift speed against fill and frequency, standard scene
scene: standard            # config/scenes/standard.yaml
grid:
  particles.fill: [0.3, 0.6]
  drive.frequency: [5.0, 6.4]
seeds: 2
run:
  duration: 5.0
  warmup: 1.0
