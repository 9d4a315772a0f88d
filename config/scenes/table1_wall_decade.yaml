# SPDX-License-Identifier: MIT
# Reading (b) of Table I (docs/reproduction, "Three readings"): the wall's damping one decade
# lower, the spheres' as printed. The twin's standard scene until issue 27.
# Walls: gamma_nw = 1.3e4 1/s read as 1.3e3 1/s, given by its restitution: e_w = 0.65 at
# 0.1 m/s (0.73 / 0.58 at 0.02 / 0.4 m/s; gamma_nw = 1298 1/s, 1.3e3 to 0.1 %).
# Spheres: Table I as printed, gamma_n = 5e3 1/s: e = 0.48 / 0.38 / 0.31 at 0.02 / 0.1 / 0.4
# m/s, less elastic than the wall. The calibration sweeps of docs/reproduction ran on it.
# Geometry and everything else: as the standard scene.
seed: 0
particles: {radius: 0.006, density: 7870.0, fill: 0.6, tracer_fraction: 0.1}
contacts:
  particle: {k_n: 1.0e4, gamma_n: 5.0e3}
  wall: {k_n: 1.0e4, restitution: 0.65, at_speed: 0.1}
base: {mu_s: 0.5, mu_d: 0.4, gravity: 9.81}
drive: {amplitude: 0.0075, frequency: 5.0}
channel:
  shape: sawtooth
  cells: 10
  passage_width: 0.016
  depth: 0.0254
  alpha_deg: 0.0
  beta_deg: 72.0
  shift: 0.0
integrator: {method: gear5, dt: 1.0e-5}
