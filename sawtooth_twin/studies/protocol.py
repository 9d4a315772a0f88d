# SPDX-License-Identifier: MIT
"""One run of a sweep, the same everywhere (the sweeps, the accuracy study's drift runs): build
the scene, run it for its length, measure the observables; a failure is a row, not a crash.

A run is built with ``Scene.from_dict`` and run by a :class:`Simulator`. Its row: the keys
(``spec.py``), then ``status`` (``ok``, ``unstable``: refused by the time-step check or caught
diverging, ``scene_error``: the scene was refused, ``error``: any other exception, a bug) with
its one-line ``message``, then the columns (empty where a run failed; ``nan`` where undefined,
e.g. no wall collision):

===================== ==============================================================
spheres               number of spheres
method, dt            integrator and time step [s] actually used
sim_time              simulated time [s] at the end (failure time for ``unstable``)
laps                  mean over spheres of |unwrapped y displacement| / channel period
stop                  what ended the run: ``duration``, ``laps`` or ``max_duration``
                      (``laps`` also when the target is first met at the cap's own check)
(observables)         every entry of ``engine.observables.OBSERVABLES``, measured after the
                      warm-up: drift_speed, drift_stderr, wall_collisions, gamma_over_90,
                      gamma_histogram, gamma_in_window, signed_gamma_histogram,
                      wall_collisions_FACE and gamma_over_90_FACE per face
                      (``ChannelGeometry.contact_faces``), contact_count, contact_duration,
                      contact_duration_stderr, kinetic_energy
setup_time            wall time [s] to build the Simulator (compile or cache load included)
wall_time             wall time [s] of the run itself
===================== ==============================================================
"""
from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from ..engine.geometry import FACES
from ..engine.observables import observe
from ..engine.scene import Scene
from ..engine.simulator import Simulator
from ..errors import SceneError
from .failures import failure
from .spec import RunLength, RunTask

# the status of a run that failed, by the kind of its failure (failures.KINDS)
STATUS_OF = {"refused": "unstable", "diverged": "unstable", "scene": "scene_error",
             "bug": "error"}
# per face of the side walls: collisions that ended on it, and the fraction above 90 deg (the
# columns a CSV from before they existed lacks: store.prepare_csv adds them, empty)
FACE_COLUMNS = tuple(f"{c}_{f}" for f in FACES for c in ("wall_collisions", "gamma_over_90"))
# every column added after the first CSVs were written (empty in their older rows)
ADDED_COLUMNS = (*FACE_COLUMNS, "gamma_in_window", "signed_gamma_histogram", "kinetic_energy")


def check_steps(length: RunLength, dt: float) -> tuple[int, int, int]:
    """The laps rule in whole steps of ``dt`` [s]: (warm-up, between checks, cap).

    Checks fall at every multiple of the second number below the cap, and at the cap itself; a
    check counts only past the warm-up (step > warm-up steps: at the warm-up's last step no
    observable has a sample yet). Steps, not seconds: the check at the cap must be recognised
    as such whatever round-off ``k * dt`` carries.
    """
    return (round(length.warmup / dt), max(1, round(length.check_every / dt)),
            round(length.max_duration / dt))


def advance(sim: Simulator, length: RunLength) -> str:
    """Run ``sim`` from step 0 for ``length``; returns what stopped it (see ``stop``).

    With laps: ``"laps"`` at the first counted check (see :func:`check_steps`) where the target
    is met, the cap's own check included (the run reached its target in the time allowed);
    ``"max_duration"`` only when the cap's check also falls short."""
    if length.laps is None:
        sim.run(length.duration)
        return "duration"
    if sim.geometry is None:
        raise SceneError("run.laps needs a channel (laps are counted along its period)")
    y0 = sim.unwrapped_positions[:, 1]
    warm, chunk, total = check_steps(length, sim.dt)
    while sim.step_count < total:
        sim.run_steps(min(chunk, total - sim.step_count))
        if sim.step_count > warm and laps_done(sim, y0) >= length.laps:
            return "laps"
    return "max_duration"


def laps_done(sim: Simulator, y0: np.ndarray) -> float:
    """Mean over spheres of |unwrapped y - y0| / period (NaN without a channel)."""
    if sim.geometry is None:
        return math.nan
    return float(np.mean(np.abs(sim.unwrapped_positions[:, 1] - y0)) / sim.geometry.period)


def run_one(task: RunTask, *, check: bool = True) -> dict[str, Any]:
    """Run one task and return its CSV row (all columns). Never raises: a failure is a row.
    ``check``: the up-front time-step check (``Simulator(check=...)``; off only for studies
    past the limit)."""
    row: dict[str, Any] = {**dict(task.values), "seed": task.seed, "run_id": task.run_id}
    sim = None
    t0 = time.perf_counter()
    try:
        scene = Scene.from_dict(task.scene)
        row.update(spheres=scene.particles.count, method=scene.integrator.method,
                   dt=scene.integrator.dt)
        sim = Simulator(scene, check=check)
        y0 = sim.unwrapped_positions[:, 1]
        t1 = time.perf_counter()
        row["setup_time"] = t1 - t0
        stop = advance(sim, task.length)
        row["wall_time"] = time.perf_counter() - t1
        row.update(status="ok", message="", sim_time=sim.time, laps=laps_done(sim, y0),
                   stop=stop, **observe(sim, task.length.warmup))
    except Exception as exc:  # a failure, a bug included, is a row: the sweep goes on
        f = failure(exc, started=sim is not None)
        row.update(status=STATUS_OF[f.kind], message=f.message)
        if f.kind == "diverged":  # caught during the run, not refused up front
            row.update(sim_time=f.time, wall_time=time.perf_counter() - t0 - row["setup_time"])
    return row
