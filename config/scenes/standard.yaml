# The paper's standard setup (Mobarakabadi et al., Table I and Sec. II-III), SI units.
# Geometry: the paper's dimension figure is missing. A dense packing of one cell must hold 21
# spheres, the paper's maximum filling (bench/calibrate_geometry.py, docs/geometry/): that ties
# the depth to the passage width. The width, 20 mm, is the one at which the dilute regime drifts
# as in the paper; at 16 mm (depth 25.4 mm) a few spheres lock into a periodic orbit at the wall
# and stop (config/sweeps/calibrate_width.yaml, docs/reproduction/README.md).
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
  passage_width: 0.020
  depth: 0.0237
  alpha_deg: 0.0
  beta_deg: 72.0
  shift: 0.0
integrator: {method: gear5, dt: 1.0e-5}
