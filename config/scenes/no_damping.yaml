# SPDX-License-Identifier: MIT
# The standard scene without dissipation in the contacts (gamma_n = gamma_nw = 0: both
# restitutions 1), for the paper's test that a finite dilute drift remains without it
# (config/sweeps/undamped.yaml). The base friction still dissipates when a sphere slides.
seed: 0
particles: {radius: 0.006, density: 7870.0, fill: 0.6, tracer_fraction: 0.1}
contacts:
  particle: {k_n: 1.0e4, gamma_n: 0.0}
  wall: {k_n: 1.0e4, gamma_n: 0.0}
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
