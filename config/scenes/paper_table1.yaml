# SPDX-License-Identifier: MIT
# Table I of the paper read literally in SI (k_n = 1e7 g/s^2 = 1e4 N/m, gamma_n = 5e3 1/s,
# gamma_nw = 1.3e4 1/s): sphere-sphere e = 0.48 / 0.38 / 0.31 and sphere-wall e = 0.14 / 0.09
# / 0.06 at 0.02 / 0.1 / 0.4 m/s (`sawtooth-twin contacts paper_table1`). Otherwise the
# standard scene (16 mm cell). Kept as the comparison row of docs/reproduction.
seed: 0
particles: {radius: 0.006, density: 7870.0, fill: 0.6, tracer_fraction: 0.1}
contacts:
  particle: {k_n: 1.0e4, gamma_n: 5.0e3}
  wall: {k_n: 1.0e4, gamma_n: 1.3e4}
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
