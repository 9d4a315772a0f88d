# SPDX-License-Identifier: MIT
# The case that showed gear5 missing a re-stick (README, "Choices": sliding -> rolling); run with
#   .venv/bin/python docs/accuracy/gear5_restick.py
"""A sliding sphere whose slip decays to zero must roll again. Until the friction direction
was held below (7/2) mu_d g dt / 0.1633 of slip, gear5 swung that direction sideways every
other step and the slip settled near that level instead of reaching zero (minimum slip
4.9e-6 / 1.2e-6 / 4.6e-7 m/s at dt 1e-6 / 1e-7 / 2.5e-8 s, never rolled), while verlet rolled.
Sphere 9 of a 30-sphere, 2-cell scene in the first calibrated cell (w = 16 mm, h = 25.4 mm)
with random rolling starts (rng seed 1); now every line should say "rolled: True"."""
import numpy as np

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.studies.spec import apply_changes, scene_data

R = 0.006
base = apply_changes(scene_data("standard"), {"channel.cells": 2, "channel.passage_width": 0.016,
                                        "channel.depth": 0.0254, "particles.fill": None,
                                        "particles.count": 30, "particles.tracer_fraction": None})
pos = Simulator(Scene.from_dict(base)).positions
rng = np.random.default_rng(1)
r, th = 0.2 * np.sqrt(rng.uniform(size=30)), rng.uniform(0, 2 * np.pi, 30)
vel = np.stack([r * np.cos(th), r * np.sin(th)], 1)
base = apply_changes(base, {"particles.count": None, "particles.positions": pos.tolist(),
                            "particles.velocities": vel.tolist(),
                            "particles.spins": np.stack([-vel[:, 1] / R, vel[:, 0] / R], 1).tolist()})
for m, dt in (("gear5", 1e-6), ("gear5", 1e-7), ("gear5", 2.5e-8), ("verlet", 1e-6), ("verlet", 1e-7)):
    s = Simulator(Scene.from_dict(apply_changes(base, {"integrator.method": m, "integrator.dt": dt})))
    s.run(0.0144)
    slips, rolled = [], False
    for _ in range(round(0.0008 / dt / 10)):          # t = 0.0144 .. 0.0152 s
        s.run_steps(10)
        v, w = s.velocities[9], s.spins[9]
        slips.append(np.hypot(v[0] - R * w[1], v[1] + R * w[0]))
        rolled |= bool(s.state.rolling[9])
    print(f"{m} dt={dt:g}: min slip {min(slips):.2g} m/s, rolled: {rolled}")
