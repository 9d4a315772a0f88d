# SPDX-License-Identifier: MIT
# Standard drive, a stronger one from 4 s, then the plate stops at 8 s: the drift rises, then
# the spheres come to rest. Times on the commander's clock (simulated seconds with use_sim_time).
type: step
steps:
  - {time: 0.0, amplitude: 0.0075, frequency: 5.0}
  - {time: 4.0, amplitude: 0.0100}
  - {time: 8.0, amplitude: 0.0}
