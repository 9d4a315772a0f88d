# SPDX-License-Identifier: MIT
# Fig 8's kinetic energy in the container frame and in the lab frame, with and without spin.
#   .venv/bin/python docs/reproduction/kinetic_energy_frames.py      (a few minutes)
"""The paper argues that the kinetic energy "decreases only by about 25 % in the jamming
regime"; it does not say in which frame or whether spin counts. fig2's kinetic_energy column is
translational, in the container frame (the frame the simulation runs in). This script reruns
fig2's standard scene (seed 0) at the drift maximum and across the jamming regime and samples
every SAMPLE seconds after the warm-up: the translational energy per sphere in the container
frame, the same in the lab frame (the plate's velocity along x, dX/dt = A omega sin(phase),
added to each sphere's), and the rotational energy, each over its value at the drift maximum
(phi/phi_c = 0.524, 110 spheres)."""
import numpy as np

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.studies.spec import load_spec

COUNTS = (110, 145, 165, 185, 200, 210)  # the drift maximum, then the jamming regime
WARMUP, DURATION, SAMPLE = 10.0, 30.0, 0.01  # [s]; 20 samples per drive period at 5 Hz

spec = load_spec("config/sweeps/fig2.yaml")
rows = {}
for task in spec.tasks():
    values = dict(task.values)
    if task.seed != 0 or values["scene"] != "standard" or values["particles.count"] not in COUNTS:
        continue
    sim = Simulator(Scene.from_dict(task.scene))
    sim.run(WARMUP)
    p, d = sim.scene.particles, sim.drive_terms
    container, lab, spin = [], [], []
    for _ in range(int(round(DURATION / SAMPLE))):
        sim.run(SAMPLE)
        v, w = sim.velocities, sim.spins
        plate = d.amplitude * d.omega * np.sin(sim.drive_phase())
        container.append(0.5 * p.mass * np.mean(np.sum(v * v, axis=1)))
        lab.append(0.5 * p.mass * np.mean((v[:, 0] + plate) ** 2 + v[:, 1] ** 2))
        spin.append(0.5 * p.inertia * np.mean(np.sum(w * w, axis=1)))
    rows[values["particles.count"]] = (np.mean(container), np.mean(lab), np.mean(spin))
    print(f"{values['particles.count']} spheres done", flush=True)

c0, lab0, spin0 = rows[COUNTS[0]]
print("\n| spheres | phi/phi_c | container frame [uJ] | lab frame [uJ] | spin [uJ] | "
      "container / at the maximum | lab / at the maximum | lab + spin / at the maximum |")
print("|---|---|---|---|---|---|---|---|")
for n, (c, lab_, s) in rows.items():  # phi/phi_c: 21 spheres per cell, 10 cells
    print(f"| {n} | {n / 210:.3g} | {1e6 * c:.3g} | {1e6 * lab_:.3g} | {1e6 * s:.3g} | "
          f"{c / c0:.2f} | {lab_ / lab0:.2f} | {(lab_ + s) / (lab0 + spin0):.2f} |")
