# SPDX-License-Identifier: MIT
# An example of contacts given by restitution (docs/contacts/README.md): the standard scene
# with the spheres given by restitution too: e = 0.9 between spheres (steel on steel) and the
# standard's e = 0.65 against the walls, both at 0.1 m/s.
seed: 0
particles: {radius: 0.006, density: 7870.0, fill: 0.6, tracer_fraction: 0.1}
contacts:
  particle: {k_n: 1.0e4, restitution: 0.9, at_speed: 0.1}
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
