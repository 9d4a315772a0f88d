# SPDX-License-Identifier: MIT
"""Run the engine on a workload through its public API, sampled like the LAMMPS run."""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from sawtooth_twin import Scene, Simulator

from .analysis import Snapshot, pair_rows
from .workload import Workload


@dataclass
class Timing:
    """seconds: wall time [s] of the production's sim.run calls (no construction, compile,
    warm-up or snapshot copies); cpu_seconds: the CPU time of the same calls [s] (what the
    process used itself, robust to other processes sharing the core); warmup_seconds [s]."""
    seconds: float = 0.0
    cpu_seconds: float = 0.0
    warmup_seconds: float = 0.0


@dataclass
class EngineRun:
    """One engine run: its Timing, the observables of each snapshot pair (analysis.pair_row),
    exact_contact_starts: finished sphere-sphere contacts whose first step lies in the
    production window, from the engine's own contact log; neighbour_builds of the whole run;
    subnormals: subnormal entries left in the state at the end (0: nothing runs slow on CPUs
    that pay for them)."""
    method: str
    steps: int
    timing: Timing
    rows: list = field(default_factory=list)
    exact_contact_starts: int = 0
    neighbour_builds: int = 0
    subnormals: int = 0


def engine_snapshots(w: Workload, method: str, *, warmup_steps: int, steps: int,
                     sample_every: int, burst: int) -> tuple[list[Snapshot], Simulator, Timing]:
    """Warm up for ``warmup_steps`` (untimed), then run ``steps``, taking a snapshot at every
    warmup_steps + k sample_every and k sample_every + burst (k = 1 ..
    steps / sample_every - 1), the steps at which LAMMPS dumps a pair (workload.lammps_input).
    Returns (snapshots, simulator, timing)."""
    if steps % sample_every or not 0 < burst < sample_every:
        raise ValueError(f"steps = {steps} must be a multiple of sample_every = {sample_every}, "
                         f"and 0 < burst = {burst} < sample_every")
    sim = Simulator(Scene.from_dict(w.scene_dict(method)))  # compiles or loads from the cache
    timing = Timing()
    t0 = time.perf_counter()
    sim.run(warmup_steps * w.dt)
    timing.warmup_seconds = time.perf_counter() - t0

    def advance(k: int) -> None:
        t, c = time.perf_counter(), time.process_time()
        sim.run(k * w.dt)
        timing.seconds += time.perf_counter() - t
        timing.cpu_seconds += time.process_time() - c

    snaps = []
    advance(sample_every)
    for _ in range(steps // sample_every - 1):
        snaps.append(Snapshot(sim.step_count, sim.positions, sim.velocities))
        advance(burst)
        snaps.append(Snapshot(sim.step_count, sim.positions, sim.velocities))
        advance(sample_every - burst)
    if sim.step_count != warmup_steps + steps:
        raise RuntimeError(f"engine ran {sim.step_count} steps, expected {warmup_steps + steps}")
    return snaps, sim, timing


def run_engine(w: Workload, method: str, *, warmup_steps: int, steps: int, sample_every: int,
               burst: int) -> EngineRun:
    """The engine's side of one benchmark run (see :func:`engine_snapshots`)."""
    snaps, sim, timing = engine_snapshots(w, method, warmup_steps=warmup_steps, steps=steps,
                                          sample_every=sample_every, burst=burst)
    ev = sim.pair_events
    starts = int(np.count_nonzero(ev[:, 2] >= warmup_steps)) if len(ev) else 0
    return EngineRun(method=method, steps=steps, timing=timing, rows=pair_rows(snaps, w, burst),
                     exact_contact_starts=starts, neighbour_builds=int(sim.neighbours.builds[0]),
                     subnormals=sum(sim.state.subnormal_counts().values()))
