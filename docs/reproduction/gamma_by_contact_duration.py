# SPDX-License-Identifier: MIT
# How Fig 5's fractions depend on which side-wall contacts count as collisions.
#   .venv/bin/python docs/reproduction/gamma_by_contact_duration.py      (about 2 minutes)
"""The fraction of side-wall contacts leaving with gamma > 90 deg (moving with the drift), for
all contacts and for those shorter than a few limits, at Fig 5's fills in the standard scene
(6.4 Hz, 7.5 mm; one seed, 60 s, the first 10 s left out; the Fig 5 spec's integrator). A
head-on sphere-wall collision of the standard scene lasts 6.8-10.5 ms at 0.2-0.02 m/s
(`sawtooth-twin contacts standard`); much longer contacts are spheres held against a wall by
the drive or by their neighbours."""
import numpy as np

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.engine.observables import post_collision_angles
from sawtooth_twin.studies.spec import load_spec

LIMITS = (0.012, 0.02, 0.03, 0.05)  # [s]
WARMUP, DURATION = 10.0, 60.0  # [s]

spec = load_spec("config/sweeps/fig5.yaml")
print("| phi/phi_c | contacts | median duration [ms] | all | "
      + " | ".join(f"< {1e3 * t:g} ms" for t in LIMITS) + " |")
print("|---|---|---|---|" + "---|" * len(LIMITS))
for task in spec.tasks():
    if task.seed != 0 or dict(task.values)["scene"] != "standard":
        continue
    sim = Simulator(Scene.from_dict(task.scene))
    sim.run(DURATION)
    ev = sim.wall_events
    ev = ev[ev[:, 1] * sim.dt >= WARMUP]
    gamma = post_collision_angles(ev)
    duration = (ev[:, 2] - ev[:, 1]) * sim.dt
    cells = [f"{100 * np.mean(gamma > 90):.1f} %"]
    for limit in LIMITS:
        short = duration < limit
        cells.append(f"{100 * np.mean(gamma[short] > 90):.1f} % ({100 * short.mean():.0f} %)")
    fill = dict(task.values)["particles.fill"]
    print(f"| {fill:g} | {len(ev)} | {1e3 * np.median(duration):.3g} | " + " | ".join(cells)
          + " |", flush=True)
print("\nIn brackets: the share of all contacts shorter than the limit.")
