# SPDX-License-Identifier: MIT
"""Where the engine's time goes on the workload: each stage of the step timed alone on frozen
states (``bench/stages.py``), and the whole step by ``sim.run``."""
from __future__ import annotations

import time

import numpy as np

from sawtooth_twin import Scene, Simulator

from ..stages import PARTS, stage_seconds
from .workload import Workload


def kernel_breakdown(w: Workload, method: str, *, warmup_steps: int, calls: int,
                     repeats: int = 5, step_repeats: int = 3, phases: int = 4) -> dict[str, float]:
    """ns per particle-step of each stage of the step (``stages.PARTS``), timed alone (best of
    ``repeats``) on the states at ``phases`` points spread over one drive period after
    ``warmup_steps``, averaged over them (how many spheres touch a wall depends on the phase);
    rebuild is one build times the builds per step; 'step': the whole kernel over one drive
    period (sim.run, median of ``step_repeats``: the cost of a step follows the drive's phase,
    so a shorter window would pick a phase); 'rest': what the stages leave of it (in the
    running kernel the stages take longer than alone on a frozen state);
    builds_per_step, neighbours_per_sphere (half list), wall_items_per_sphere."""
    n = w.count
    sim = Simulator(Scene.from_dict(w.scene_dict(method)))
    sim.run(warmup_steps * w.dt)
    per_period = round(1.0 / (w.frequency * w.dt))
    b0, runs = int(sim.neighbours.builds[0]), []
    for _ in range(step_repeats):
        t0 = time.perf_counter()
        sim.run(per_period * w.dt)
        runs.append(time.perf_counter() - t0)
    steps = per_period * step_repeats
    builds_per_step = (int(sim.neighbours.builds[0]) - b0) / steps
    sums: dict[str, float] = {}
    counts = np.zeros(2)
    for _ in range(phases):
        sim.run(per_period // phases * w.dt)
        for name, t in stage_seconds(sim, calls=calls, repeats=repeats).items():
            sums[name] = sums.get(name, 0.0) + t / phases
        nl = sim.neighbours
        counts += (nl.pair_start[-1] / n / phases, nl.wall_start[-1] / n / phases)
    out = {k: v / n * 1e9 for k, v in sums.items()}
    out["rebuild"] *= builds_per_step
    out["step"] = float(np.median(runs)) / (per_period * n) * 1e9
    out["rest"] = out["step"] - sum(out.get(k, 0.0) for k in PARTS)
    out["builds_per_step"] = builds_per_step
    out["neighbours_per_sphere"], out["wall_items_per_sphere"] = (float(c) for c in counts)
    return out
