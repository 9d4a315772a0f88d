# SPDX-License-Identifier: MIT
"""The stability report: hard cases, each run in its own process under a wall-clock limit.

Each :class:`Case` is the standard scene (``config/scenes/standard.yaml``) with dotted-key changes
(as in sweep specs; ``None`` deletes a key), run for ``duration`` simulated seconds. It runs in a
fresh spawned process that is killed after ``timeout`` wall seconds, and ends as exactly one of

- ``ran``: finished; with a sanity summary sampled 50 times over the run: the largest
  sphere-sphere and sphere-wall overlap as a fraction of the diameter, the largest speed [m/s],
  whether the kinetic energy stayed finite, and the drift speed [m/s] over the second half;
- ``refused``: the scene was refused before any step (``SceneError`` from the scene's checks,
  or ``SimulationUnstable`` from ``limits.check_scene``), with its message;
- ``diverged``: ``SimulationUnstable`` raised during the run by a run-time guard (NaN, overlap
  above 25 % of d, runaway speed), with the time and the particle;
- ``hang``: no result within the timeout (the process is killed);
- ``failed``: anything else, including a NaN left in a finished state: a bug, reported as is.

``sawtooth-twin stability`` runs :data:`CASES` and writes ``stability.csv`` and ``stability.md``
(default folder ``docs/stability``).
"""
from __future__ import annotations

import csv
import json
import math
import multiprocessing
import platform
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numba
import numpy as np
from tqdm import tqdm

from ..engine.limits import check_scene, max_stable_dt
from ..engine.proximity import closest_pair
from ..engine.scene import Scene
from ..engine.simulator import Simulator
from .failures import failure, one_line
from .markdown import table
from .spec import apply_changes, scene_data

OUTCOMES = ("ran", "refused", "diverged", "hang", "failed")
SAMPLES = 50  # sanity samples per case (the wall distance costs ~0.1 ms per sphere)
STEEL = 1.0e9  # k_n of real steel [N/m]


@dataclass(frozen=True)
class Case:
    """One hard case: ``changes`` to the standard scene (dotted keys), ``duration`` [s] to run,
    ``expected`` outcome, and ``dt_factor``: if given, dt = dt_factor * max_stable_dt(scene)."""
    name: str
    asked: str
    changes: Mapping[str, Any] = field(default_factory=dict)
    duration: float = 0.3
    expected: str = "ran"
    dt_factor: float | None = None
    note: str = ""
    checked: bool = True  # False: skip limits.check_scene, to test the run-time guards alone


@dataclass(frozen=True)
class Result:
    """What a case did. Lengths as fractions of the diameter, speeds [m/s], times [s]; ``None``
    where the case did not get that far."""
    case: str
    asked: str
    expected: str
    outcome: str
    message: str
    note: str = ""
    spheres: int | None = None
    dt: float | None = None
    sim_time: float | None = None
    max_overlap_pair: float | None = None
    max_overlap_wall: float | None = None
    max_speed: float | None = None
    energy_finite: bool | None = None
    drift_speed: float | None = None
    drift_stderr: float | None = None
    wall_time: float = 0.0
    changes: str = ""


def _line(d: float) -> list[list[float]]:
    """Spheres along the channel's centre line, each touching the next (spacing d)."""
    return [[0.0, 0.03 + i * d] for i in range(20)]


_D = 0.012
_STEEL = {"contacts.particle.k_n": STEEL, "contacts.wall.k_n": STEEL}
_NO_FILL = {"particles.fill": None, "particles.tracer_fraction": None}

CASES: tuple[Case, ...] = (
    Case("standard", "the standard scene (reference)", duration=0.5),
    Case("steel_paper_dt", "real steel k_n = 1e9 N/m (spheres and walls) at dt = 1e-5 s",
         _STEEL, expected="refused"),
    Case("steel_suggested_dt", "real steel at the largest dt the refusal names",
         _STEEL, duration=0.2, dt_factor=1.0),
    Case("steel_verlet", "real steel with velocity Verlet at its largest dt",
         {**_STEEL, "integrator.method": "verlet"}, duration=0.2, dt_factor=1.0),
    Case("zero_damping", "gamma_n = 0 for spheres and walls (the wall's e = 1)",
         {"contacts.particle.gamma_n": 0.0, "contacts.wall.restitution": 1.0}, duration=1.0),
    Case("zero_damping_frictionless", "gamma_n = 0 and no base friction (nothing dissipates)",
         {"contacts.particle.gamma_n": 0.0, "contacts.wall.restitution": 1.0, "base": None},
         duration=1.0, note="the drive pumps energy in: watch max_speed"),
    Case("amplitude_30mm", "A = 30 mm (paper: up to 7.5 mm), f = 5 Hz",
         {"drive.amplitude": 0.03}, duration=0.5),
    Case("frequency_30Hz", "f = 30 Hz (paper: up to 6.4 Hz), A = 7.5 mm",
         {"drive.frequency": 30.0}, expected="refused",
         note="Table I contacts are too soft for 2.9 m/s impacts"),
    Case("frequency_30Hz_stiffer", "f = 30 Hz with k_n = 1e5 N/m at the largest dt",
         {"drive.frequency": 30.0, "contacts.particle.k_n": 1e5, "contacts.wall.k_n": 1e5},
         dt_factor=1.0),
    Case("amplitude_30mm_frequency_30Hz", "A = 30 mm and f = 30 Hz",
         {"drive.amplitude": 0.03, "drive.frequency": 30.0}, expected="refused"),
    Case("amplitude_30mm_frequency_30Hz_stiffer", "A = 30 mm, f = 30 Hz, k_n = 1e6 N/m at the "
         "largest dt", {"drive.amplitude": 0.03, "drive.frequency": 30.0,
                        "contacts.particle.k_n": 1e6, "contacts.wall.k_n": 1e6}, dt_factor=1.0),
    Case("amplitude_50mm_frequency_50Hz_steel", "A = 50 mm, f = 50 Hz, real steel at the largest "
         "dt", {**_STEEL, "drive.amplitude": 0.05, "drive.frequency": 50.0}, duration=0.1,
         dt_factor=1.0),
    Case("fill_1", "phi/phi_c = 1: every site of the dense packing taken (210 spheres)",
         {"particles.fill": 1.0}, duration=0.5),
    Case("overfilled_fill", "phi/phi_c = 1.05", {"particles.fill": 1.05}, expected="refused"),
    Case("overfilled_count", "count = 211, one above the capacity of 10 cells",
         {**_NO_FILL, "particles.count": 211}, expected="refused"),
    Case("touching_chain", "20 spheres in a line, each touching the next (distance = d)",
         {**_NO_FILL, "particles.positions": _line(_D)}, duration=0.5),
    Case("touching_head_on", "2 spheres touching, approaching at 0.5 m/s each",
         {**_NO_FILL, "particles.positions": [[0.0, 0.05], [0.0, 0.05 + _D]],
          "particles.velocities": [[0.0, 0.5], [0.0, -0.5]]}, duration=0.1),
    Case("overlapping_start", "2 spheres starting 10 % of d inside each other",
         {**_NO_FILL, "particles.positions": [[0.0, 0.05], [0.0, 0.05 + 0.9 * _D]]},
         expected="refused"),
    Case("dt_at_limit", "dt = the largest dt check_scene accepts", duration=0.5, dt_factor=1.0),
    Case("dt_beyond_limit", "dt = 1.05 x that", expected="refused", dt_factor=1.05),
    Case("dt_at_integrator_limit", "dt = 2 x that (gear5's own stability limit)",
         expected="refused", dt_factor=2.0),
    Case("dt_verlet_at_limit", "velocity Verlet at its largest accepted dt",
         {"integrator.method": "verlet"}, duration=0.5, dt_factor=1.0),
    Case("one_sphere", "a single sphere", {**_NO_FILL, "particles.count": 1}, duration=0.5),
    Case("largest", "100 cells at phi/phi_c = 1: 2100 spheres", {"particles.fill": 1.0,
                                                                 "channel.cells": 100},
         duration=0.1),
    Case("spinning_start", "a sphere spinning at 300 rad/s (rim speed 1.8 m/s), plate at rest",
         {**_NO_FILL, "particles.positions": [[0.0, 0.03], [0.0, 0.2]],
          "particles.spins": [[-300.0, 0.0], [0.0, 0.0]], "drive.amplitude": 0.0},
         duration=1.0,
         note="base friction turns the spin into rolling at (2/7) R w = 0.51 m/s; the reference "
              "speed of the checks and guards counts it"),
    Case("guards_without_check", "real steel at 30 x its largest stable dt, the up-front check "
         "bypassed", _STEEL, duration=0.3, expected="diverged", checked=False, dt_factor=30.0,
         note="what check_scene refuses, run anyway: the run-time guards must stop it (the "
              "check is conservative: steel at 1e-5 s, refused above, runs 0.3 s when forced; "
              "see docs/accuracy for how far past the limit the physics holds)"),
)


# ----------------------------------------------------------------------------- one case (child)

def build_scene(case: Case, base: Mapping[str, Any]) -> Scene:
    """The case's Scene (raises SceneError like any scene)."""
    data = apply_changes(base, case.changes)
    if case.dt_factor is not None:
        data = apply_changes(data, {"integrator.dt": case.dt_factor
                                    * max_stable_dt(Scene.from_dict(data))})
    return Scene.from_dict(data)


def max_overlaps(sim) -> tuple[float, float]:
    """Largest sphere-sphere and sphere-wall overlap now, as fractions of the diameter."""
    d = sim.scene.particles.diameter
    pos = sim.positions
    close = closest_pair(pos, d, sim.geometry.period if sim.geometry is not None else None)
    pair = 0.0 if close is None else (d - close[2]) / d
    wall = 0.0
    if sim.geometry is not None:
        wall = max(0.0, float(np.max(0.5 * d - sim.geometry.clearance(pos)))) / d
    return pair, wall


# the outcome of a case that ended early, by the kind of its failure (failures.KINDS)
OUTCOME_OF = {"scene": "refused", "refused": "refused", "diverged": "diverged", "bug": "failed"}


def _identity(case: Case) -> dict[str, str]:
    """The Result fields that name a case (its changes as JSON)."""
    return {"case": case.name, "asked": case.asked, "expected": case.expected,
            "note": case.note, "changes": json.dumps(dict(case.changes), default=repr)}


def run_case(case: Case, base: Mapping[str, Any], *,
             make_simulator: Callable[..., Simulator] = Simulator) -> Result:
    """Run one case in this process and classify it (never raises). ``make_simulator``
    builds the run from (scene, check=...): the Simulator, or for a test one that fails the
    way no guard should let it."""
    t0 = time.perf_counter()
    out = _identity(case)

    def done(outcome: str, message: str, **more: Any) -> Result:
        return Result(outcome=outcome, message=one_line(message),
                      wall_time=time.perf_counter() - t0, **out, **more)

    sim, started = None, False
    try:
        scene = build_scene(case, base)
        out.update(spheres=scene.particles.count, dt=scene.integrator.dt)
        if case.checked:
            check_scene(scene)
        started = True  # from here a SimulationUnstable is a run-time guard's
        sim = make_simulator(scene, check=False)  # checked above when the case asks for it
        overlap_p, overlap_w, vmax, finite = *max_overlaps(sim), 0.0, True
        steps = round(case.duration / sim.dt)
        for k in range(1, SAMPLES + 1):
            sim.run((round(k * steps / SAMPLES) - sim.step_count) * sim.dt)
            p, w = max_overlaps(sim)
            v = sim.velocities
            overlap_p, overlap_w = max(overlap_p, p), max(overlap_w, w)
            vmax = max(vmax, float(np.max(np.hypot(v[:, 0], v[:, 1]))))
            finite = finite and math.isfinite(sim.kinetic_energy())
        state = np.concatenate([sim.positions.ravel(), sim.velocities.ravel(),
                                sim.spins.ravel()])
        summary = dict(sim_time=sim.time, max_overlap_pair=overlap_p, max_overlap_wall=overlap_w,
                       max_speed=vmax, energy_finite=finite)
        if not (finite and np.all(np.isfinite(state))):
            return done("failed", "the run finished with NaN or infinity in its state", **summary)
        drift = sim.drift_velocity(since=0.5 * sim.time)
        return done("ran", f"max overlap {100 * overlap_p:.3g} % of d (spheres), "
                           f"{100 * overlap_w:.3g} % (walls); max speed {vmax:.3g} m/s; "
                           f"kinetic energy finite; drift {1e3 * drift.mean:.3g} "
                           f"+- {1e3 * drift.stderr:.2g} mm/s",
                    drift_speed=drift.mean, drift_stderr=drift.stderr, **summary)
    except Exception as exc:  # a failure, a bug included, is an outcome: the report goes on
        f = failure(exc, started=started)
        message = f.message if f.kind == "bug" else f"{f.error}: {f.message}"
        more = {"sim_time": f.time} if f.kind == "diverged" else (
            {"sim_time": sim.time} if f.kind == "bug" and sim is not None else {})
        return done(OUTCOME_OF[f.kind], message, **more)


def _child(conn, case: Case, base: Mapping[str, Any]) -> None:
    conn.send(run_case(case, base))
    conn.close()


def run_guarded(case: Case, base: Mapping[str, Any] | None = None, *,
                timeout: float = 300.0) -> Result:
    """Run ``case`` in a fresh process; a process still busy after ``timeout`` wall seconds is
    killed and the case is a ``hang``; a process that dies without an answer is ``failed``."""
    base = standard_scene() if base is None else base
    ctx = multiprocessing.get_context("spawn")  # a clean interpreter: no inherited numba state
    recv, send = ctx.Pipe(duplex=False)
    t0 = time.perf_counter()
    proc = ctx.Process(target=_child, args=(send, case, base), daemon=True)
    proc.start()
    send.close()
    common = _identity(case)
    try:
        if recv.poll(timeout):
            return recv.recv()
        outcome, message = "hang", f"no result after {timeout:g} s of wall time; killed"
    except EOFError:
        proc.join(5.0)
        outcome, message = "failed", f"the case's process died (exit code {proc.exitcode})"
    finally:
        if proc.is_alive():
            proc.kill()
        proc.join()
        recv.close()
    return Result(outcome=outcome, message=message, wall_time=time.perf_counter() - t0,
                  **common)


def standard_scene() -> dict:
    """The standard scene as a plain dict."""
    return scene_data("standard")


# ----------------------------------------------------------------------------- the report

def run_report(cases: Sequence[Case] = CASES, *, timeout: float = 300.0,
               progress: bool = True) -> list[Result]:
    """Run every case, one guarded process at a time (so wall times do not compete)."""
    base = standard_scene()
    results = []
    with tqdm(cases, unit="case", disable=not progress) as bar:
        for case in bar:
            bar.set_description(case.name)
            results.append(run_guarded(case, base, timeout=timeout))
    return results


def _fmt(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def write_report(results: Sequence[Result], folder: str | Path, *, command: str,
                 wall_time: float) -> tuple[Path, Path]:
    """Write ``stability.csv`` (every field) and ``stability.md`` (the table) into ``folder``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    csv_path, md_path = folder / "stability.csv", folder / "stability.md"
    fields = list(Result.__dataclass_fields__)
    with open(csv_path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields, lineterminator="\n")
        writer.writeheader()
        for r in results:
            writer.writerow({k: "" if v is None else v for k, v in asdict(r).items()})
    counts = {o: sum(r.outcome == o for r in results) for o in OUTCOMES}
    unexpected = [r.case for r in results if r.outcome != r.expected]
    lines = [
        "# Stability on stiff and extreme cases",
        "",
        f"Produced by `{command}` in {wall_time:.0f} s on {time.strftime('%Y-%m-%d')} "
        f"({platform.machine()}, {multiprocessing.cpu_count()} cores, Python "
        f"{platform.python_version()}, numba {numba.__version__}). Every case is the standard "
        "scene (`config/scenes/standard.yaml`) with the changes listed in `stability.csv`, run "
        "in its own process that is killed if it has not answered within the timeout.",
        "",
        "Outcomes: **ran** (finished; largest overlaps, speed and finite energy sampled "
        f"{SAMPLES} times, drift over the second half), **refused** (the scene checks or "
        "`check_scene` said no before any step), **diverged** (a run-time guard raised "
        "`SimulationUnstable` with time and particle), **hang** (killed at the timeout), "
        "**failed** (anything else: a bug). *wall* is the case's time in its process: engine "
        "imports, the cell packing (about 2 s) and the first compile of a kernel shape (about "
        "25 s, then cached on disk) included, so it is longer from a clean clone.",
        "",
        "Totals: " + ", ".join(f"{n} {o}" for o, n in counts.items()) + "; "
        + (f"different from expected: {', '.join(unexpected)}." if unexpected
           else "every case as expected."),
        "",
        *table(("case", "asked", "expected", "outcome", "message", "spheres", "dt [s]",
                "simulated [s]", "wall [s]"),
               ((f"`{r.case}`", r.asked, r.expected, f"**{r.outcome}**",
                 r.message + (f" *({r.note})*" if r.note else ""), _fmt(r.spheres), _fmt(r.dt),
                 _fmt(r.sim_time), f"{r.wall_time:.1f}") for r in results)),
    ]
    md_path.write_text("\n".join(lines) + "\n")
    return csv_path, md_path
