# SPDX-License-Identifier: MIT
# The paper's standard setup (Mobarakabadi et al., Table I and Sec. II-III), SI units, with
# both of Table I's damping constants read one decade lower (docs/reproduction, "Three
# readings": the decision and its evidence; Table I literally: paper_table1; only the wall's
# a decade lower: table1_wall_decade).
# The paper matched its constants to "a steel sphere bouncing of a steel plate (respectively a
# plexiglass plate for the particle wall collisions)" and calls its spheres "comparatively
# elastic". Read literally Table I gives e = 0.38 between spheres and e_w = 0.09 at the wall
# (0.1 m/s): neither bounce looks like that. One decade lower on both:
# Spheres: gamma_n = 5e2 1/s, e = 0.92 / 0.89 / 0.86 at 0.02 / 0.1 / 0.4 m/s (steel on steel).
# Walls: gamma_nw = 1.3e3 1/s, given by its restitution: e_w = 0.65 at 0.1 m/s (0.73 / 0.58
# at 0.02 / 0.4 m/s; gamma_nw = 1298 1/s, 1.3e3 to 0.1 %): steel on plexiglass, the softer
# and lossier partner, less elastic than steel on steel.
# Geometry: the paper's dimension figure is missing. A dense packing of one cell must hold 21
# spheres, the paper's maximum filling (bench/calibrate_geometry.py, docs/geometry/): that ties
# the depth to the passage width; w = 16 mm is the physics brief's area estimate
# (docs/model.md).
seed: 0
particles: {radius: 0.006, density: 7870.0, fill: 0.6, tracer_fraction: 0.1}
contacts:
  particle: {k_n: 1.0e4, gamma_n: 5.0e2}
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
