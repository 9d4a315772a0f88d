"""The accuracy study: error against run time for each integrator (``sawtooth-twin accuracy``).

Three studies, each over a range of dt per integrator (gear5, verlet):

- **a**, single head-on collisions (sphere-sphere and sphere-wall, Table I contacts of the
  standard scene, impact speeds :data:`COLLISION_SPEEDS`): restitution coefficient and contact
  duration against :mod:`.reference` (scipy DOP853 at rtol 1e-12, written apart from the
  engine). Error: the largest relative error over the cases. dt from 1e-6 s to the largest dt
  ``stability.check_scene`` accepts for every case.
- **b**, trajectory error of a short dense run: :data:`TRAJECTORY` spheres in a two-cell
  sawtooth channel, started at random velocities and rolling, run for a few collisions. Error:
  the largest distance [m] of any sphere from a gear5 run at 1e-7 s, over evenly spaced
  checkpoints; the reference's own uncertainty is its distance from gear5 at 2e-7 s.
- **c**, the drift speed of the standard scene: several seeds per dt (each a warm-up then a
  measured span, as a sweep run: :func:`..sweep.run_one`), against gear5 at 2.5e-6 s. The
  standard error of a setting's mean drift is the spread of one run, pooled over all finished
  checked settings, over sqrt(seeds); a difference combines the setting's and the
  reference's. dt runs past the check's limit too, inside
  :func:`unchecked` (the run-time guards still apply); those rows say ``checked = false``.

Work is measured as wall seconds of the engine's run (set-up and compilation excluded): a, the
whole set of collisions (best of ``repeats``); b, the run; c, wall seconds per simulated second
(median over seeds). Runs execute as Dask tasks on a local cluster (one single-threaded worker
per core) or, with ``workers=0``, in this process.

:func:`conclude` picks the cheapest checked setting whose drift is within the tolerance of the
reference, a difference counting as an error only when it is larger than the tolerance *and*
resolved (more than 2 standard errors) at that dt and at every finer dt of the integrator;
:data:`FAST_INTEGRATOR` is that setting (``sawtooth-twin sweep --fast``).
"""
from __future__ import annotations

import csv
import math
import multiprocessing
import platform
import time
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping, Sequence

import numpy as np

# The cheapest integrator and dt that keep the standard scene's drift speed within 2 % of the
# reference (as far as the study can resolve it): docs/accuracy/accuracy.md, "Conclusion"
# (sawtooth-twin accuracy, 2026-12-13). Used by `sawtooth-twin sweep --fast`.
FAST_INTEGRATOR = {"method": "verlet", "dt": 2.66e-4}

METHODS = ("gear5", "verlet")
STUDIES = ("a", "b", "c")
TOLERANCE = 0.02          # the drift criterion: 2 % of the reference
RESOLVED_SIGMAS = 2.0     # a difference is resolved beyond this many standard errors
MIN_DT = 1e-6             # [s] the smallest dt of studies a and b
N_DTS = 12                # dts per integrator in studies a and b

COLLISION_SPEEDS = (0.05, 0.2, 0.5)   # [m/s] the standard scene's impacts reach ~0.5 m/s
COLLISION_KINDS = ("sphere-sphere", "sphere-wall")
COLLISION_GAP = 1e-4                  # [m] start this far from contact


@dataclass(frozen=True)
class TrajectorySetup:
    """Study b: ``count`` spheres in ``cells`` cells of the standard channel, velocities
    uniform in a disc of radius ``speed`` [m/s] and rolling, run ``duration`` [s], compared at
    ``checkpoints`` evenly spaced times with gear5 at ``reference_dt`` [s] (its uncertainty:
    the distance to gear5 at ``check_dt``)."""
    count: int = 30
    cells: int = 2
    speed: float = 0.2
    duration: float = 0.05
    checkpoints: int = 10
    reference_dt: float = 1e-7
    check_dt: float = 2e-7
    seed: int = 0


@dataclass(frozen=True)
class DriftSetup:
    """Study c: ``seeds`` seeds per setting, each run ``duration`` [s] of which ``warmup`` [s]
    are left out; the reference is ``reference`` (method, dt)."""
    seeds: int = 10
    duration: float = 17.0
    warmup: float = 2.0
    reference: tuple = ("gear5", 2.5e-6)


TRAJECTORY = TrajectorySetup()
DRIFT = DriftSetup()


@dataclass
class Row:
    """One line of ``accuracy.csv``. ``study``: a, b, c (c_seed: one seed of c).
    ``quantity``: restitution, duration, position (b against the gear5 reference),
    position_own (b against the same integrator at the reference dt), drift_speed,
    contact_duration. ``error``: relative for a and c (signed for c), metres for b.
    ``wall_time`` [s]: see the module docstring (per simulated second for c). ``resolved``:
    the error exceeds RESOLVED_SIGMAS x ``error_stderr`` (c) or x the reference's own
    uncertainty (b)."""
    study: str
    quantity: str
    method: str
    dt: float
    checked: bool = True
    runs: int = 1
    status: str = "ok"
    value: float = math.nan
    value_stderr: float = math.nan
    reference: float = math.nan
    reference_stderr: float = math.nan
    error: float = math.nan
    error_stderr: float = math.nan
    resolved: bool | None = None
    wall_time: float = math.nan
    steps: int = 0
    seed: int | None = None
    note: str = ""


# ----------------------------------------------------------------------------- helpers

@contextmanager
def unchecked() -> Iterator[None]:
    """Within this block a Simulator skips ``stability.check_scene`` (its run-time guards
    against NaN, deep overlap and runaway speed still run). Only for the study's runs past the
    check's limit, which the report marks ``checked = false``."""
    from unittest import mock

    from ..engine import limits as stability

    with mock.patch.object(stability, "check_scene", lambda scene: None):
        yield


def standard_scene() -> dict:
    """``config/scenes/standard.yaml`` as a plain dict."""
    from .stability import standard_scene as load

    return load()


def _with_integrator(scene: Mapping[str, Any], method: str, dt: float) -> dict:
    from .sweep import apply_changes

    return apply_changes(scene, {"integrator.method": method, "integrator.dt": float(dt)})


def scene_limit(scene: Mapping[str, Any], method: str) -> float:
    """The largest dt [s] ``check_scene`` accepts for ``scene`` with ``method``."""
    from ..engine.scene import Scene
    from ..engine.limits import max_stable_dt

    return max_stable_dt(Scene.from_dict(_with_integrator(scene, method, 1e-6)))


def round_down(x: float, digits: int = 3) -> float:
    """x rounded down to ``digits`` significant digits (a dt that stays within a limit)."""
    scale = 10.0 ** (math.floor(math.log10(x)) - digits + 1)
    return math.floor(x / scale * (1 + 1e-12)) * scale


def dt_range(top: float, n: int = N_DTS, bottom: float = MIN_DT) -> list[float]:
    """n dts [s] evenly spaced in log from ``bottom`` to ``top`` (3 significant digits, the
    top one rounded down so that it stays accepted)."""
    if not (0 < bottom < top):
        raise ValueError(f"dt range {bottom:g} to {top:g} s; need 0 < bottom < top")
    out = [float(f"{x:.3g}") for x in np.geomspace(bottom, top, n)[:-1]]
    return sorted(set(out + [round_down(top)]))


def _fmt_dt(dt: float) -> str:
    return f"{dt:.3g}"


# ----------------------------------------------------------------------------- a: collisions

@dataclass(frozen=True)
class CollisionCase:
    """One head-on collision: ``scene`` (dict without integrator), run ``duration`` [s];
    the contact law's k_n [N/m], gamma_n [1/s], m_eff [kg] and d [m] for the reference."""
    kind: str
    speed: float
    scene: dict = field(compare=False)
    duration: float
    k_n: float
    gamma_n: float
    m_eff: float
    d: float

    @property
    def label(self) -> str:
        return f"{self.kind} at {self.speed:g} m/s"

    def reference(self) -> tuple[float, float]:
        """(restitution, contact duration [s]) from the scipy reference."""
        from ..engine.contact_reference import hertz_collision

        return hertz_collision(self.speed, k_n=self.k_n, gamma_n=self.gamma_n,
                               m_eff=self.m_eff, d=self.d)


def collision_cases(base: Mapping[str, Any] | None = None, *,
                    speeds: Sequence[float] = COLLISION_SPEEDS,
                    kinds: Sequence[str] = COLLISION_KINDS) -> tuple[CollisionCase, ...]:
    """The single collisions of study a, with the particles and contact laws of ``base``
    (default: the standard scene). speeds [m/s]: approach speeds."""
    from ..engine.scene import Scene
    from ..engine.contact_reference import undamped_hertz_duration

    base = standard_scene() if base is None else base
    laws = Scene.from_dict(base)  # gamma_n as the engine gets it (also when given by e)
    p = base["particles"]
    radius, density = float(p["radius"]), float(p["density"])
    d = 2.0 * radius
    mass = density * 4.0 / 3.0 * math.pi * radius ** 3
    out = []
    for kind in kinds:
        if kind not in COLLISION_KINDS:
            raise ValueError(f"collision kind {kind!r}; allowed: {', '.join(COLLISION_KINDS)}")
        for v in speeds:
            if not (v > 0 and math.isfinite(v)):
                raise ValueError(f"collision speed {v!r}; allowed: a finite speed > 0 m/s")
            if kind == "sphere-sphere":
                law, m_eff = base["contacts"]["particle"], mass / 2.0
                solved = laws.particle_contacts
                particles = {"positions": [[-radius - COLLISION_GAP, 0.0],
                                           [radius + COLLISION_GAP, 0.0]],
                             "velocities": [[v / 2, 0.0], [-v / 2, 0.0]]}
                scene = {"contacts": {"particle": dict(law)}}
                approach = 2 * COLLISION_GAP / v
            else:
                law, m_eff = base["contacts"]["wall"], mass
                solved = laws.wall_contacts
                width = 0.05
                particles = {"positions": [[width / 2 - radius - COLLISION_GAP, 0.05]],
                             "velocities": [[v, 0.0]]}
                scene = {"contacts": {"wall": dict(law)},
                         "channel": {"shape": "straight", "width": width, "length": 0.1}}
                approach = COLLISION_GAP / v
            k_n, gamma_n = solved.k_n, solved.gamma_n
            scene = {"seed": 0, "particles": {"radius": radius, "density": density,
                                              **particles}, **scene}
            # long enough for the contact to end: damping only shortens it
            duration = approach + 4 * undamped_hertz_duration(v, k_n=k_n, m_eff=m_eff, d=d)
            out.append(CollisionCase(kind, float(v), scene, duration, k_n, gamma_n, m_eff, d))
    return tuple(out)


def collision_limit(cases: Sequence[CollisionCase], method: str) -> float:
    """The largest dt [s] the check accepts for every case."""
    return min(scene_limit(c.scene, method) for c in cases)


@dataclass(frozen=True)
class CollisionTask:
    """Every collision case at one (method, dt), timed as the best of ``repeats``."""
    method: str
    dt: float
    cases: tuple
    repeats: int = 3

    study = "a"

    @property
    def label(self) -> str:
        return f"a {self.method} {_fmt_dt(self.dt)}"

    def cost(self) -> float:
        return sum(len(c.scene["particles"]["positions"]) * c.duration / self.dt
                   for c in self.cases)

    def run(self) -> dict:
        """{"restitution": [...], "duration": [s, ...] per case, "wall": s, "steps": n}."""
        from ..engine.scene import Scene
        from ..engine.simulator import Simulator

        best, e, tc, steps = math.inf, [], [], 0
        for rep in range(max(1, self.repeats)):
            wall, e, tc, steps = 0.0, [], [], 0
            for case in self.cases:
                sim = Simulator(Scene.from_dict(_with_integrator(case.scene, self.method,
                                                                 self.dt)))
                t0 = time.perf_counter()
                sim.run(case.duration)
                wall += time.perf_counter() - t0
                steps += sim.step_count
                if case.kind == "sphere-sphere":
                    durations = sim.contact_durations()
                    vel = sim.velocities
                    e.append((vel[1, 0] - vel[0, 0]) / case.speed)
                else:
                    durations = sim.wall_contact_durations()
                    e.append(-sim.velocities[0, 0] / case.speed)
                # exactly one finished contact, or the measurement means nothing
                tc.append(float(durations[0]) if len(durations) == 1 else math.nan)
            best = min(best, wall)
        return {"restitution": e, "duration": tc, "wall": best, "steps": steps}


def collision_study(dts: Mapping[str, Sequence[float]] | None = None, *,
                    cases: Sequence[CollisionCase] | None = None,
                    repeats: int = 3) -> "Study":
    """Study a. dts: {method: [dt, ...]} (default: :func:`dt_range` up to the cases' limit)."""
    cases = tuple(collision_cases() if cases is None else cases)
    if dts is None:
        dts = {m: dt_range(collision_limit(cases, m)) for m in METHODS}
    tasks = [CollisionTask(m, float(dt), cases, repeats) for m in dts for dt in dts[m]]
    refs: dict = {}

    def prepare() -> None:
        for case in cases:
            refs[case] = case.reference()

    def summarize(results: Sequence[dict]) -> list[Row]:
        if not refs:
            prepare()
        rows = []
        for task, res in zip(tasks, results):
            for j, quantity in enumerate(("restitution", "duration")):
                rel = [abs(x / refs[case][j] - 1.0) for case, x in zip(cases, res[quantity])]
                k = int(np.nanargmax(rel)) if np.any(np.isfinite(rel)) else 0
                c = cases[k]
                ref = refs[c][j]
                bad = [cases[i].label for i, r in enumerate(rel) if not math.isfinite(r)]
                rows.append(Row(
                    study="a", quantity=quantity, method=task.method, dt=task.dt,
                    runs=len(cases), status="ok" if not bad else "error",
                    value=res[quantity][k], reference=ref,
                    error=float(np.max(rel)) if not bad else math.nan,
                    wall_time=res["wall"], steps=res["steps"],
                    note=(f"largest of {len(cases)} collisions: {c.label}" if not bad else
                          f"no single finished contact in: {', '.join(bad)}")))
        return rows

    return Study("a", tasks, summarize, prepare)


# ----------------------------------------------------------------------------- b: trajectories

def trajectory_scene(setup: TrajectorySetup = TRAJECTORY,
                     base: Mapping[str, Any] | None = None) -> dict:
    """Study b's scene (without integrator): the standard scene cut to ``setup.cells`` cells
    with ``setup.count`` spheres at sites of the dense packing, velocities drawn uniformly in a
    disc of radius ``setup.speed`` and spins that make them roll (no slip)."""
    from ..engine.geometry import channel_geometry
    from ..engine.scene import Scene
    from ..engine.simulator import initial_positions
    from .sweep import apply_changes

    base = standard_scene() if base is None else base
    data = apply_changes(base, {"channel.cells": setup.cells, "particles.fill": None,
                                "particles.tracer_fraction": None,
                                "particles.count": setup.count, "seed": setup.seed})
    scene = Scene.from_dict(data)
    rng = np.random.default_rng(setup.seed)
    geom = channel_geometry(scene.channel, scene.particles.radius)
    pos = initial_positions(scene, geom, rng)
    r = setup.speed * np.sqrt(rng.uniform(size=setup.count))
    phi = rng.uniform(0.0, 2.0 * math.pi, setup.count)
    vel = np.stack([r * np.cos(phi), r * np.sin(phi)], axis=1)
    radius = scene.particles.radius
    spin = np.stack([-vel[:, 1] / radius, vel[:, 0] / radius], axis=1)  # rolling: v_w = 0
    data = apply_changes(data, {"particles.count": None, "particles.positions": pos.tolist(),
                                "particles.velocities": vel.tolist(),
                                "particles.spins": spin.tolist()})
    data.pop("integrator", None)
    return data


def checkpoint_dt(dt: float, setup: TrajectorySetup) -> float:
    """dt [s] shortened so that a whole number of steps ends at every checkpoint."""
    span = setup.duration / setup.checkpoints
    return span / math.ceil(span / dt * (1 - 1e-12))


@dataclass(frozen=True)
class TrajectoryTask:
    """One run of study b: unwrapped positions at every checkpoint."""
    method: str
    dt: float
    scene: dict = field(compare=False)
    setup: TrajectorySetup = TRAJECTORY
    role: str = "run"   # run, reference (gear5 at reference_dt), check (gear5 at check_dt)
    repeats: int = 1    # the run is deterministic: repeats only refine its wall time (best)

    study = "b"

    @property
    def label(self) -> str:
        return f"b {self.method} {_fmt_dt(self.dt)}"

    def cost(self) -> float:
        return self.setup.count * self.setup.duration / self.dt

    def run(self) -> dict:
        """{"positions": (checkpoints, n, 2) [m], "wall": s, "steps": n}."""
        from ..engine.scene import Scene
        from ..engine.simulator import Simulator

        per = round(self.setup.duration / self.setup.checkpoints / self.dt)
        best = math.inf
        for _ in range(max(1, self.repeats)):
            sim = Simulator(Scene.from_dict(_with_integrator(self.scene, self.method,
                                                             self.dt)))
            out, wall = [], 0.0
            for _ in range(self.setup.checkpoints):
                t0 = time.perf_counter()
                sim.run_steps(per)
                wall += time.perf_counter() - t0
                out.append(sim.unwrapped_positions)
            best = min(best, wall)
        return {"positions": np.array(out), "wall": best, "steps": sim.step_count}


def _max_distance(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.hypot(*(a - b).transpose(2, 0, 1))))


def trajectory_study(dts: Mapping[str, Sequence[float]] | None = None, *,
                     setup: TrajectorySetup = TRAJECTORY, repeats: int = 3) -> "Study":
    """Study b. dts: {method: [dt, ...]} (default: :func:`dt_range` up to the scene's limit);
    each dt is shortened to end on the checkpoints (:func:`checkpoint_dt`); wall time: the
    best of ``repeats`` runs."""
    scene = trajectory_scene(setup)
    if dts is None:
        dts = {m: dt_range(scene_limit(scene, m)) for m in METHODS}
    tasks = [TrajectoryTask(m, checkpoint_dt(float(dt), setup), scene, setup, "run", repeats)
             for m in dts for dt in dts[m]]
    ref_dt = checkpoint_dt(setup.reference_dt, setup)
    extra = [TrajectoryTask("gear5", ref_dt, scene, setup, "reference"),
             TrajectoryTask("gear5", checkpoint_dt(setup.check_dt, setup), scene, setup,
                            "check")]
    own = {m: TrajectoryTask(m, ref_dt, scene, setup, "own") for m in dts if m != "gear5"}
    all_tasks = tasks + extra + list(own.values())

    def summarize(results: Sequence[dict]) -> list[Row]:
        res = dict(zip(range(len(all_tasks)), results))
        ref = res[len(tasks)]["positions"]
        floor = _max_distance(res[len(tasks) + 1]["positions"], ref)
        own_pos = {m: res[len(tasks) + 2 + i]["positions"] for i, m in enumerate(own)}
        own_pos["gear5"] = ref
        rows = [Row(study="b", quantity="reference_check", method="gear5",
                    dt=all_tasks[len(tasks) + 1].dt, error=floor,
                    wall_time=res[len(tasks) + 1]["wall"], steps=res[len(tasks) + 1]["steps"],
                    note=f"gear5 at {_fmt_dt(all_tasks[len(tasks) + 1].dt)} s against the "
                         f"reference, gear5 at {_fmt_dt(ref_dt)} s: the reference's own "
                         "uncertainty")]
        for i, task in enumerate(tasks):
            pos = res[i]["positions"]
            err = _max_distance(pos, ref)
            rows.append(Row(study="b", quantity="position", method=task.method, dt=task.dt,
                            status="ok" if math.isfinite(err) else "error",
                            reference_stderr=floor, error=err,
                            resolved=bool(err > RESOLVED_SIGMAS * floor),
                            wall_time=res[i]["wall"], steps=res[i]["steps"],
                            note=f"against gear5 at {_fmt_dt(ref_dt)} s"))
            if task.method in own:
                err_own = _max_distance(pos, own_pos[task.method])
                rows.append(Row(study="b", quantity="position_own", method=task.method,
                                dt=task.dt, error=err_own, wall_time=res[i]["wall"],
                                steps=res[i]["steps"],
                                note=f"against {task.method} at {_fmt_dt(ref_dt)} s"))
        own_rows = [Row(study="b", quantity="reference_own", method=m, dt=ref_dt,
                        error=_max_distance(own_pos[m], ref),
                        note=f"{m} at {_fmt_dt(ref_dt)} s against gear5 at the same dt")
                    for m in own]
        return rows + own_rows

    return Study("b", all_tasks, summarize)


# ----------------------------------------------------------------------------- c: drift speed

@dataclass(frozen=True)
class DriftTask:
    """One seed of study c at (method, dt): a sweep run (see :func:`..sweep.run_one`);
    ``checked`` False runs it inside :func:`unchecked`."""
    method: str
    dt: float
    seed: int
    scene: dict = field(compare=False)
    duration: float
    warmup: float
    checked: bool = True

    study = "c"

    @property
    def label(self) -> str:
        return f"c {self.method} {_fmt_dt(self.dt)} seed {self.seed}"

    spheres: int = 1

    def cost(self) -> float:
        return self.spheres * self.duration / self.dt

    def run(self) -> dict:
        from .sweep import RunLength, RunTask, run_id, run_one

        scene = {**_with_integrator(self.scene, self.method, self.dt), "seed": self.seed}
        length = RunLength(duration=self.duration, warmup=self.warmup)
        task = RunTask(run_id(scene, length), (("integrator.method", self.method),
                                               ("integrator.dt", self.dt)), self.seed, scene,
                       length)
        if self.checked:
            return run_one(task)
        with unchecked():
            return run_one(task)


def drift_dts(scene: Mapping[str, Any] | None = None) -> dict[str, list[float]]:
    """Study c's dts [s]: for gear5 the reference 2.5e-6, 5e-6, the paper's 1e-5 and the
    check's limit, for verlet 1e-5 to its limit; then 2x, 4x (and 8x for gear5) the limit."""
    scene = standard_scene() if scene is None else scene
    g, v = (round_down(scene_limit(scene, m)) for m in METHODS)
    return {"gear5": [2.5e-6, 5e-6, 1e-5, g, 2 * g, 4 * g, 8 * g],
            "verlet": [1e-5, 2.5e-5, 5e-5, 1e-4, 2e-4, v, 2 * v, 4 * v]}


def drift_study(dts: Mapping[str, Sequence[float]] | None = None, *,
                setup: DriftSetup = DRIFT, scene: Mapping[str, Any] | None = None,
                seeds: Sequence[int] | None = None) -> "Study":
    """Study c on ``scene`` (default: the standard scene); dts: {method: [dt, ...]} (default
    :func:`drift_dts`); the reference setting is added if missing. Runs past the check's
    limit are marked unchecked and run inside :func:`unchecked`."""
    scene = standard_scene() if scene is None else dict(scene)
    scene.pop("integrator", None)
    dts = {m: list(v) for m, v in (drift_dts(scene) if dts is None else dts).items()}
    ref_m, ref_dt = setup.reference
    if ref_dt not in dts.setdefault(ref_m, []):
        dts[ref_m].insert(0, ref_dt)
    limits = {m: scene_limit(scene, m) for m in dts}
    seeds = tuple(range(setup.seeds)) if seeds is None else tuple(seeds)
    from ..engine.scene import Scene

    spheres = Scene.from_dict(_with_integrator(scene, ref_m, ref_dt)).particles.count
    tasks = [DriftTask(m, float(dt), s, scene, setup.duration, setup.warmup,
                       checked=dt <= limits[m], spheres=spheres)
             for m in dts for dt in dts[m] for s in seeds]

    def summarize(results: Sequence[dict]) -> list[Row]:
        by: dict = {}
        for task, row in zip(tasks, results):
            by.setdefault((task.method, task.dt), []).append((task, row))
        rows = []
        for (m, dt), runs in by.items():
            failed = [r for t, r in runs if r["status"] != "ok"]
            status = "ok" if not failed else (
                f"{'unstable' if all(r['status'] == 'unstable' for r in failed) else 'failed'} "
                f"in {len(failed)} of {len(runs)} seeds")
            note = ""
            if failed:
                first = min(failed, key=lambda r: r.get("sim_time") or math.inf)
                note = f"first failure: {first['message'][:160]}"
            for t, r in runs:
                rows.append(Row(
                    study="c_seed", quantity="drift_speed", method=m, dt=dt,
                    checked=t.checked, status=r["status"], value=r.get("drift_speed", math.nan),
                    value_stderr=r.get("drift_stderr", math.nan),
                    wall_time=_per_second(r), steps=round(t.duration / dt), seed=t.seed,
                    note=r["message"][:160]))
            walls = [_per_second(r) for t, r in runs if r["status"] == "ok"]
            for quantity in ("drift_speed", "contact_duration"):
                vals = np.array([r[quantity] for t, r in runs if r["status"] == "ok"], float)
                rows.append(Row(study="c", quantity=quantity, method=m, dt=dt,
                                checked=runs[0][0].checked, runs=len(vals), status=status,
                                value=float(np.mean(vals)) if len(vals) else math.nan,
                                value_stderr=_stderr(vals),
                                wall_time=float(np.median(walls)) if walls else math.nan,
                                steps=round(runs[0][0].duration / dt), note=note))
        for quantity in ("drift_speed", "contact_duration"):
            _compare(rows, quantity, (ref_m, ref_dt), by)
        return rows

    return Study("c", tasks, summarize)


def _compare(rows: list[Row], quantity: str, reference: tuple, by: Mapping) -> None:
    """Fill the reference and the difference of study c's ``quantity`` rows in place. The
    standard error of a setting's mean is s / sqrt(n) with s the spread of one run pooled over
    every finished checked setting (many more degrees of freedom than one setting's seeds);
    a difference combines the setting's and the reference's."""
    mine = [r for r in rows if r.study == "c" and r.quantity == quantity]
    ref = next(r for r in mine if (r.method, r.dt) == reference)
    if ref.runs < 2 or ref.status != "ok":
        raise RuntimeError(f"the reference {reference} of study c has {ref.runs} finished "
                           f"seeds ({ref.status}); it needs 2 or more, all finished")
    ss, dof = 0.0, 0
    for (m, dt), runs in by.items():
        vals = np.array([r[quantity] for t, r in runs if r["status"] == "ok"], float)
        if runs[0][0].checked and len(vals) == len(runs) > 1 and np.all(np.isfinite(vals)):
            ss += float(np.sum((vals - vals.mean()) ** 2))
            dof += len(vals) - 1
    spread = math.sqrt(ss / dof)
    for r in mine:
        r.reference = ref.value
        r.reference_stderr = spread / math.sqrt(ref.runs)
        if r is ref:
            r.error, r.error_stderr = 0.0, r.reference_stderr / abs(ref.value)
            r.note = "the reference" + (f"; {r.note}" if r.note else "")
        elif r.runs:
            r.error = (r.value - ref.value) / abs(ref.value)
            r.error_stderr = spread * math.sqrt(1 / r.runs + 1 / ref.runs) / abs(ref.value)
            r.resolved = bool(abs(r.error) > RESOLVED_SIGMAS * r.error_stderr)


def run_spread(rows: Sequence[Row], quantity: str = "drift_speed") -> float:
    """The pooled standard deviation of one run's ``quantity`` in study c (see
    :func:`_compare`), recovered from the reference row."""
    ref = next(r for r in rows if r.study == "c" and r.quantity == quantity
               and r.note.startswith("the reference"))
    return ref.reference_stderr * math.sqrt(ref.runs)


def seed_correlation(rows: Sequence[Row]) -> float:
    """Mean over finished settings of the correlation, seed by seed, between a setting's
    drift and the reference's: near 0 when the warm-up has erased the common start."""
    seeds = [r for r in rows if r.study == "c_seed" and r.status == "ok"]
    ref = next((r for r in rows if r.study == "c" and r.quantity == "drift_speed"
                and r.note.startswith("the reference")), None)
    if ref is None:
        return math.nan
    base = {r.seed: r.value for r in seeds if (r.method, r.dt) == (ref.method, ref.dt)}
    out = []
    for key in {(r.method, r.dt) for r in seeds} - {(ref.method, ref.dt)}:
        pairs = [(base[r.seed], r.value) for r in seeds if (r.method, r.dt) == key
                 and r.seed in base]
        if len(pairs) > 2:
            out.append(float(np.corrcoef(np.array(pairs).T)[0, 1]))
    return float(np.mean(out)) if out else math.nan


def _per_second(run: Mapping[str, Any]) -> float:
    wall, sim = run.get("wall_time"), run.get("sim_time")
    return float(wall) / float(sim) if wall and sim else math.nan


def _stderr(values: np.ndarray) -> float:
    values = np.asarray(values, dtype=float)
    return float(np.std(values, ddof=1) / math.sqrt(len(values))) if len(values) > 1 \
        else math.nan


# ----------------------------------------------------------------------------- running

@dataclass
class Study:
    """A study's tasks (each with ``run() -> dict``) and how its results become rows."""
    name: str
    tasks: list
    summarize: Callable[[Sequence[dict]], list[Row]]
    prepare: Callable[[], None] | None = None  # work for this process while the tasks run


def execute(task: Any) -> dict:
    """Run one task (the function Dask workers call)."""
    return task.run()


def _warm(scene: dict) -> float:
    """Compile (or load) the kernel of ``scene``'s shape in this worker; returns seconds."""
    from ..engine.scene import Scene
    from ..engine.simulator import Simulator

    t0 = time.perf_counter()
    with unchecked():
        Simulator(Scene.from_dict(scene)).run_steps(1)
    return time.perf_counter() - t0


def _shapes(studies: Sequence[Study]) -> list[dict]:
    """One small scene per kernel shape the tasks will need."""
    from ..engine.plan import Plan
    from ..engine.scene import Scene

    seen, tried, out = set(), set(), []
    for study in studies:
        for t in study.tasks:
            scenes = ([c.scene for c in t.cases] if isinstance(t, CollisionTask)
                      else [t.scene])
            for s in scenes:
                if (id(s), t.method) in tried:  # same scene dict, same integrator: same shape
                    continue
                tried.add((id(s), t.method))
                data = _with_integrator(s, t.method, t.dt)
                plan = Plan.of(Scene.from_dict(data))
                if plan not in seen:
                    seen.add(plan)
                    out.append(data)
    return out


def run_studies(studies: Sequence[Study], *, workers: int | None = None,
                progress: bool = True) -> list[Row]:
    """Run every task of ``studies`` and return their rows, study by study.

    workers: local Dask worker processes (default: one per core); 0 runs the tasks here, in
    order. The progress bar counts particle-steps (a task's planned steps x spheres)."""
    from tqdm import tqdm

    tasks = [(i, t) for i, s in enumerate(studies) for t in s.tasks]
    results: dict[int, list] = {i: [None] * len(s.tasks) for i, s in enumerate(studies)}
    index = {id(t): k for s in studies for k, t in enumerate(s.tasks)}
    total = sum(t.cost() for _, t in tasks)
    bar = tqdm(total=total, unit="ps", unit_scale=True, disable=not progress, smoothing=0.05,
               desc="accuracy")
    try:
        if workers == 0:
            for i, t in tasks:
                bar.set_postfix_str(t.label)
                results[i][index[id(t)]] = execute(t)
                bar.update(t.cost())
            for s in studies:
                if s.prepare:
                    s.prepare()
        else:
            _run_on_dask(studies, tasks, results, index, workers, bar)
    finally:
        bar.close()
    rows = []
    for i, s in enumerate(studies):
        rows += s.summarize(results[i])
    return rows


def _run_on_dask(studies, tasks, results, index, workers, bar) -> None:
    from dask.distributed import Client, LocalCluster, as_completed

    from .sweep import default_workers

    if workers is not None and workers < 0:
        raise ValueError(f"workers = {workers}; allowed: 0 (this process) or more")
    n = workers or default_workers()
    with LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        # compile each kernel shape once, spread over the workers, before the timed runs
        client.gather([client.submit(_warm, s, pure=False) for s in _shapes(studies)])
        # longest first (and prioritised so), so that the last tasks left are short ones
        order = sorted(tasks, key=lambda it: -it[1].cost())
        futures = {client.submit(execute, t, pure=False,
                                 priority=int(math.log10(t.cost() + 1) * 100)): (i, t)
                   for i, t in order}
        for s in studies:  # the references computed here while the workers run
            if s.prepare:
                s.prepare()
        for fut in as_completed(futures):
            i, t = futures[fut]
            results[i][index[id(t)]] = fut.result()
            fut.release()
            bar.set_postfix_str(t.label, refresh=False)
            bar.update(t.cost())


# ----------------------------------------------------------------------------- conclusion

@dataclass(frozen=True)
class Conclusion:
    """The cheapest checked setting of study c that keeps the drift within ``tolerance``
    (see :func:`conclude`); ``speedup``: baseline wall time / its wall time."""
    method: str
    dt: float
    error: float
    error_stderr: float
    wall_time: float
    baseline: tuple
    baseline_wall_time: float
    speedup: float
    resolution: float          # median over settings of RESOLVED_SIGMAS x error_stderr
    tolerance: float
    passing: tuple             # (method, dt) of every accepted setting
    trend: dict                # its method -> (bias at its dt, stderr) of a linear fit


def accepted(row: Row, tolerance: float = TOLERANCE) -> bool:
    """A drift difference counts as an error only when it is larger than ``tolerance`` and
    resolved (beyond RESOLVED_SIGMAS standard errors)."""
    if row.status != "ok" or not math.isfinite(row.error):
        return False
    if row.error == 0.0 and row.note.startswith("the reference"):
        return True
    return not (abs(row.error) > tolerance and abs(row.error) > RESOLVED_SIGMAS
                * row.error_stderr)


def conclude(rows: Sequence[Row], *, tolerance: float = TOLERANCE,
             baseline: tuple = ("gear5", 1e-5)) -> Conclusion | None:
    """The cheapest (smallest wall time per simulated second) checked setting of study c whose
    drift passes :func:`accepted` at its dt and at every finer checked dt of its integrator.
    None without a study c."""
    drift = [r for r in rows if r.study == "c" and r.quantity == "drift_speed"]
    if not drift:
        return None
    passing = []
    for m in sorted({r.method for r in drift}):
        for r in sorted((r for r in drift if r.method == m and r.checked), key=lambda r: r.dt):
            if not accepted(r, tolerance):
                break
            passing.append(r)
    base = next((r for r in drift if (r.method, r.dt) == baseline), None)
    finite = [r for r in passing if math.isfinite(r.wall_time)]
    if not finite:
        return None
    best = min(finite, key=lambda r: r.wall_time)
    sig = [RESOLVED_SIGMAS * r.error_stderr for r in drift
           if math.isfinite(r.error_stderr) and r.error != 0.0]
    base_wall = base.wall_time if base is not None else math.nan
    return Conclusion(method=best.method, dt=best.dt, error=best.error,
                      error_stderr=best.error_stderr, wall_time=best.wall_time,
                      baseline=baseline, baseline_wall_time=base_wall,
                      speedup=base_wall / best.wall_time,
                      resolution=float(np.median(sig)) if sig else math.nan,
                      tolerance=tolerance, passing=tuple((r.method, r.dt) for r in passing),
                      trend={best.method: linear_trend(drift, best.method, best.dt)})


def linear_trend(drift: Sequence[Row], method: str, at: float) -> tuple[float, float]:
    """Weighted least-squares line drift = v0 + b dt over the checked, finished settings of
    ``method`` (each weighted by its seeds: errors from the pooled spread of one run); returns
    (b at / |v_ref|, its standard error): the bias a linear-in-dt model gives at dt = ``at``,
    relative to the reference. (nan, nan) with fewer than 3 points."""
    pts = [r for r in drift if r.method == method and r.checked and r.status == "ok"
           and r.runs > 0]
    if len(pts) < 3:
        return math.nan, math.nan
    spread = run_spread(drift)
    x = np.array([r.dt for r in pts])
    y = np.array([r.value for r in pts])
    w = np.array([r.runs for r in pts]) / spread ** 2
    a = np.stack([np.ones_like(x), x], axis=1)
    cov = np.linalg.inv(a.T @ (a * w[:, None]))
    coef = cov @ (a.T @ (w * y))
    ref = abs(pts[0].reference)
    return float(coef[1] * at / ref), float(math.sqrt(cov[1, 1]) * at / ref)


# ----------------------------------------------------------------------------- the report

def write_csv(rows: Sequence[Row], path: str | Path) -> Path:
    """Every row, every field (floats as repr, booleans lower case, None empty)."""
    from .sweep import csv_cell

    path = Path(path)
    names = [f.name for f in fields(Row)]
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=names, lineterminator="\n")
        writer.writeheader()
        for r in rows:
            writer.writerow({k: csv_cell(v) for k, v in asdict(r).items()})
    return path


_COLOURS = {"gear5": "tab:blue", "verlet": "tab:orange"}


def write_plot(rows: Sequence[Row], path: str | Path) -> Path:
    """work_precision.png: one log-log panel per study present (error against wall time, one
    line per integrator, dt written at the points)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    present = [s for s in STUDIES if any(r.study == s for r in rows)]
    fig, axes = plt.subplots(1, max(1, len(present)), figsize=(6.2 * max(1, len(present)), 5.4),
                             squeeze=False)
    for ax, s in zip(axes[0], present):
        {"a": _panel_a, "b": _panel_b, "c": _panel_c}[s](ax, [r for r in rows if r.study == s])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _annotate(ax, xs, ys, dts, colour) -> None:
    for x, y, dt in zip(xs, ys, dts):
        if math.isfinite(x) and math.isfinite(y) and y > 0:
            ax.annotate(f"{dt:.2g}", (x, y), textcoords="offset points", xytext=(3, 3),
                        fontsize=6, color=colour)


def _series(rows: Sequence[Row], method: str, quantity: str) -> list[Row]:
    """The finished rows of one integrator and quantity, in dt order."""
    return sorted((r for r in rows if r.method == method and r.quantity == quantity and
                   r.status == "ok"), key=lambda r: r.dt)


def _error_lines(ax, rows: Sequence[Row], lines: Sequence[tuple[str, str, str]]) -> None:
    """Error against wall time of each integrator, one line per (quantity, style, label with
    {m} for the method); the first quantity gets its dt written at the points."""
    for m in METHODS:
        for k, (q, style, label) in enumerate(lines):
            sel = _series(rows, m, q)
            if not sel:
                continue
            xs, ys = [r.wall_time for r in sel], [r.error for r in sel]
            ax.plot(xs, ys, style, color=_COLOURS.get(m), ms=4, lw=1, label=label.format(m=m))
            if k == 0:
                _annotate(ax, xs, ys, [r.dt for r in sel], _COLOURS.get(m))


def _panel_a(ax, rows: Sequence[Row]) -> None:
    _error_lines(ax, rows, (("restitution", "o-", "{m}: restitution"),
                            ("duration", "s--", "{m}: contact duration")))
    ax.set_xlabel("wall time of the collisions [s]")
    ax.set_ylabel("largest relative error")
    ax.set_title("(a) single collisions vs scipy reference (dt [s] at the points)", fontsize=9)


def _panel_b(ax, rows: Sequence[Row]) -> None:
    _error_lines(ax, rows, (("position", "o-", "{m} vs gear5 reference"),
                            ("position_own", "^:", "{m} vs {m} at the reference dt")))
    floor = [r for r in rows if r.quantity == "reference_check"]
    if floor:
        ax.axhline(floor[0].error, color="grey", ls="--", lw=1,
                   label=f"reference uncertainty (gear5 {floor[0].dt:.2g} vs reference)")
    ax.set_xlabel("wall time of the run [s]")
    ax.set_ylabel("largest position difference [m]")
    ax.set_title("(b) trajectory of a short dense run vs gear5 reference", fontsize=9)


def _panel_c(ax, rows: Sequence[Row]) -> None:
    drift = [r for r in rows if r.quantity == "drift_speed" and math.isfinite(r.error)
             and r.error != 0.0]
    for m in METHODS:
        sel = sorted((r for r in drift if r.method == m), key=lambda r: r.dt)
        if not sel:
            continue
        colour = _COLOURS.get(m)
        xs = np.array([r.wall_time for r in sel])
        ys = np.array([abs(r.error) for r in sel])
        es = np.array([r.error_stderr for r in sel])
        ax.plot(xs, ys, "-", color=colour, lw=1, label=f"{m}: |drift - reference| / reference")
        for r, x, y, e in zip(sel, xs, ys, es):
            filled = bool(r.resolved)
            marker = "o" if r.checked else "D"
            ax.errorbar([x], [y], yerr=[[min(e, 0.9 * y)], [e]], fmt=marker, color=colour,
                        ms=5, mfc=colour if filled else "white", capsize=2, lw=1)
            note = _fmt_dt(r.dt) + ("" if r.checked else " unchecked") + \
                ("" if r.status == "ok" else " (failed seeds)")
            ax.annotate(note, (x, y), textcoords="offset points", xytext=(4, 2), fontsize=6,
                        color=colour)
    sig = [RESOLVED_SIGMAS * r.error_stderr for r in drift if math.isfinite(r.error_stderr)]
    if sig:
        band = float(np.median(sig))
        ax.axhspan(1e-4, band, color="grey", alpha=0.15,
                   label=f"noise: {RESOLVED_SIGMAS:g} sigma of a difference ({100 * band:.1f} %,"
                         " median)")
    ax.axhline(TOLERANCE, color="red", ls="--", lw=1, label=f"{100 * TOLERANCE:g} % criterion")
    ax.plot([], [], "o", mfc="white", color="k", label="open: not resolved (< 2 sigma)")
    ax.plot([], [], "D", color="k", label="diamond: past the check (unchecked)")
    small = [abs(r.error) for r in drift if abs(r.error) > 0]
    ax.set_ylim(bottom=min([1e-3] + [0.5 * x for x in small]))
    ax.set_xlabel("wall seconds per simulated second (median of seeds)")
    ax.set_ylabel("relative drift difference (error bars: 1 sigma)")
    ax.set_title("(c) drift speed, standard scene, vs gear5 at the smallest dt", fontsize=9)


def _f(x: float, spec: str = ".3g") -> str:
    return "" if x is None or (isinstance(x, float) and not math.isfinite(x)) else \
        format(x, spec)


def _pct(x: float, digits: int = 1) -> str:
    return "" if not math.isfinite(x) else f"{100 * x:+.{digits}f} %"


def engine_version() -> str:
    """The git commit of the package, and which of its files differ from it ('' without git)."""
    import subprocess

    root = Path(__file__).resolve().parents[2]
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True, timeout=10, check=True).stdout
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--",
                                "sawtooth_twin"], capture_output=True, text=True, timeout=10,
                               check=True).stdout.split("\n")
    except (OSError, subprocess.SubprocessError):
        return ""
    changed = sorted(line[3:] for line in dirty if line.strip())
    return f"commit {head.strip()}" + (f" with uncommitted changes to {', '.join(changed)}"
                                       if changed else "")


def write_markdown(rows: Sequence[Row], path: str | Path, *, command: str, wall_time: float,
                   conclusion: Conclusion | None, drift: DriftSetup = DRIFT,
                   trajectory: TrajectorySetup = TRAJECTORY, engine: str | None = None) -> Path:
    """accuracy.md: how each study was done, its table, the conclusion and its limits.
    engine: the code version the rows were measured with (default: :func:`engine_version`)."""
    import numba

    engine = engine_version() if engine is None else engine

    lines = [
        "# Accuracy: error against run time of each integrator",
        "",
        f"Produced by `{command}` in {wall_time:.0f} s wall on {time.strftime('%Y-%m-%d')} "
        f"({platform.machine()}, {multiprocessing.cpu_count()} cores shared with other jobs, "
        f"Python {platform.python_version()}, numba {numba.__version__}"
        + (f"; engine at {engine} when the run started" if engine else "") + "). Files: "
        "`accuracy.csv` (every row, including each seed of study c), `work_precision.png`. "
        "Wall times are the engine's run only (set-up and compilation excluded), measured "
        "while other processes shared the machine: read them to about +-20 %.",
        "",
    ]
    if conclusion is not None:
        lines += _conclusion_md(conclusion, rows, drift)
    a = [r for r in rows if r.study == "a"]
    if a:
        lines += [
            "## (a) Single collisions",
            "",
            "Head-on sphere-sphere and sphere-wall collisions with the standard scene's "
            f"contact laws at {', '.join(f'{v:g}' for v in COLLISION_SPEEDS)} m/s, against "
            "`sawtooth_twin/reports/reference.py` (scipy DOP853, rtol 1e-12). Error: the "
            "largest relative error of the six; wall time: all six runs (best of 3). The "
            "engine measures a contact's duration in whole steps, so its error is at least of "
            "order dt / t_c.",
            "",
            "| integrator | dt [s] | restitution error | worst case | duration error "
            "| worst case | wall [s] |",
            "|---|---|---|---|---|---|---|",
        ]
        for m in METHODS:
            for dt in sorted({r.dt for r in a if r.method == m}):
                e = next(r for r in a if (r.method, r.dt, r.quantity) == (m, dt, "restitution"))
                d = next(r for r in a if (r.method, r.dt, r.quantity) == (m, dt, "duration"))
                lines.append(f"| {m} | {_fmt_dt(dt)} | {_f(e.error, '.2e')} | "
                             f"{e.note.split(': ')[-1]} | {_f(d.error, '.2e')} | "
                             f"{d.note.split(': ')[-1]} | {_f(e.wall_time, '.3g')} |")
        lines.append("")
    b = [r for r in rows if r.study == "b"]
    if b:
        check = next((r for r in b if r.quantity == "reference_check"), None)
        own = [r for r in b if r.quantity == "reference_own"]
        lines += [
            "## (b) Trajectory of a short dense run",
            "",
            f"{trajectory.count} spheres in {trajectory.cells} cells of the standard channel "
            f"(fill {trajectory.count / (21 * trajectory.cells):.2f}), standard contacts, base "
            f"and drive, started at sites of the dense packing with velocities uniform in a "
            f"disc of {trajectory.speed:g} m/s, rolling, run {trajectory.duration:g} s. Error: "
            f"the largest distance of any sphere from the reference, gear5 at "
            f"{trajectory.reference_dt:g} s, over {trajectory.checkpoints} evenly spaced "
            "checkpoints (each dt is shortened so that the checkpoints fall on whole steps). "
            "The trajectories are chaotic; the run is short enough that the reference "
            "converges: " + (f"gear5 at {_fmt_dt(check.dt)} s is {check.error:.2g} m from it"
                             if check else "") + "; " +
            "; ".join(f"{r.method} at the same dt is {r.error:.2g} m from it" for r in own) +
            ". `own` is the distance to the same integrator at the reference dt.",
            "",
            "| integrator | dt [s] | error vs gear5 reference [m] | resolved | error vs own "
            "[m] | wall [s] |",
            "|---|---|---|---|---|---|",
        ]
        for m in METHODS:
            for r in sorted((r for r in b if r.method == m and r.quantity == "position"),
                            key=lambda r: r.dt):
                o = next((x for x in b if x.quantity == "position_own" and
                          (x.method, x.dt) == (m, r.dt)), None)
                lines.append(f"| {m} | {_fmt_dt(r.dt)} | {_f(r.error, '.2e')} | "
                             f"{'yes' if r.resolved else 'no'} | "
                             f"{_f(o.error, '.2e') if o else '(same)'} | "
                             f"{_f(r.wall_time, '.3g')} |")
        lines.append("")
    c = [r for r in rows if r.study == "c" and r.quantity == "drift_speed"]
    if c:
        cd = {(r.method, r.dt): r for r in rows if r.study == "c" and
              r.quantity == "contact_duration"}
        ref = next((r for r in c if r.note.startswith("the reference")), c[0])
        lines += [
            "## (c) Drift speed of the standard scene",
            "",
            f"{drift.seeds} seeds per setting (the same seeds everywhere), each run "
            f"{drift.duration:g} s of which the first {drift.warmup:g} s are left out. Reference: "
            f"{ref.method} at {_fmt_dt(ref.dt)} s, drift {1e3 * ref.value:.2f} +- "
            f"{1e3 * ref.reference_stderr:.2f} mm/s. One run's drift scatters by "
            f"{1e3 * run_spread(rows):.2f} mm/s ({100 * run_spread(rows) / abs(ref.value):.1f}"
            " % of the reference; standard deviation pooled over every finished checked "
            "setting), so a setting's mean has the standard error spread / sqrt(seeds), and a "
            "difference combines the setting's and the reference's; the columns *drift* show "
            "each setting's own scatter over sqrt(seeds) instead. Every setting runs the same "
            "seeds, but after the warm-up the runs are independent: the seed-by-seed "
            f"correlation with the reference averages {seed_correlation(rows):+.2f}. A "
            f"difference within {RESOLVED_SIGMAS:g} standard errors is *not resolved*, not an "
            "error. Settings "
            "past the check's limit ran with `stability.check_scene` bypassed "
            "(`reports.accuracy.unchecked`, the run-time guards still on): *unchecked*.",
            "",
            "| integrator | dt [s] | checked | seeds ok | drift [mm/s] | difference | "
            "resolved | contact duration [ms] | wall s per sim s | status |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        for m in METHODS:
            for r in sorted((r for r in c if r.method == m), key=lambda r: r.dt):
                k = cd.get((m, r.dt))
                diff = "reference" if r.note.startswith("the reference") else \
                    (f"{_pct(r.error)} +- {100 * r.error_stderr:.1f} %"
                     if math.isfinite(r.error) else "")
                lines.append(
                    f"| {m} | {_fmt_dt(r.dt)} | {'yes' if r.checked else '**no**'} | "
                    f"{r.runs} | {_f(1e3 * r.value, '.2f')} +- {_f(1e3 * r.value_stderr, '.2f')}"
                    f" | {diff} | {'' if r.resolved is None else ('yes' if r.resolved else 'no')}"
                    f" | {_f(1e3 * k.value, '.3f') if k else ''} | {_f(r.wall_time, '.3g')} | "
                    f"{r.status}{(': ' + r.note) if r.note and r.status != 'ok' else ''} |")
        lines.append("")
    Path(path).write_text("\n".join(lines) + "\n")
    return Path(path)


def _conclusion_md(c: Conclusion, rows: Sequence[Row], drift: DriftSetup) -> list[str]:
    trend = "; ".join(f"{_pct(b)} +- {100 * e:.1f} %" for m, (b, e) in c.trend.items()
                      if math.isfinite(b))
    bound = abs(c.error) + RESOLVED_SIGMAS * c.error_stderr
    steps = c.dt / c.baseline[1]
    return [
        "## Conclusion",
        "",
        f"**The cheapest setting that keeps the drift speed within {100 * c.tolerance:g} % of "
        f"the reference, as far as this budget resolves it: {c.method} at dt = "
        f"{_fmt_dt(c.dt)} s**, difference {_pct(c.error)} +- {100 * c.error_stderr:.1f} % "
        f"(1 sigma), {c.wall_time:.3g} wall s per simulated second, **{c.speedup:.1f}x faster "
        f"than the paper's {c.baseline[0]} at {_fmt_dt(c.baseline[1])} s** "
        f"({c.baseline_wall_time:.3g} s per simulated second, measured in the same study; "
        f"{steps:.3g}x fewer steps, each {c.speedup / steps:.2f}x cheaper). "
        "`sawtooth-twin sweep --fast` uses it (`reports.accuracy.FAST_INTEGRATOR`).",
        "",
        f"Rule: a difference counts as an error only when it is larger than "
        f"{100 * c.tolerance:g} % *and* resolved (beyond {RESOLVED_SIGMAS:g} standard errors), "
        "at the setting and at every finer dt of the same integrator; only settings the "
        "up-front check accepts are candidates (a sweep refuses the others). Accepted: "
        + ", ".join(f"{m} {_fmt_dt(dt)}" for m, dt in c.passing) + ".",
        "",
        f"**What the budget resolves.** With {drift.seeds} seeds x "
        f"{drift.duration - drift.warmup:g} s per setting, "
        f"{RESOLVED_SIGMAS:g} standard errors of a difference are {100 * c.resolution:.1f} % "
        "(median over settings): "
        + (f"the {100 * c.tolerance:g} % criterion can only be checked to that level. "
           f"What is shown: no setting of {c.method} up to {_fmt_dt(c.dt)} s differs "
           f"resolvably from the reference, and at {RESOLVED_SIGMAS:g} sigma the chosen "
           f"setting's bias is below |{_pct(c.error)}| + {100 * c.resolution:.1f} % = "
           f"{100 * bound:.1f} %; that it is below {100 * c.tolerance:g} % is not shown."
           if c.resolution > c.tolerance else
           f"the {100 * c.tolerance:g} % criterion is resolved.")
        + (f" A straight line drift(dt) fitted to every checked {c.method} setting "
           f"(a model, not a measurement; it pools their seeds) puts the bias at "
           f"{_fmt_dt(c.dt)} s at {trend}." if trend else ""),
        "",
    ] + _limits_md(c, rows)


def _limits_md(c: Conclusion, rows: Sequence[Row]) -> list[str]:
    """What else the data say about the limits of the study (all from the rows)."""
    out = ["**Also measured.**", ""]
    cd = [r for r in rows if r.study == "c" and r.quantity == "contact_duration" and r.checked
          and r.status == "ok" and math.isfinite(r.error)]
    if cd:
        worst = max(cd, key=lambda r: abs(r.error))
        out.append(f"- Mean sphere-sphere contact duration: every checked setting within "
                   f"{_pct(worst.error, 2)} +- {100 * worst.error_stderr:.2f} % of the "
                   f"reference's {1e3 * worst.reference:.2f} ms (largest: {worst.method} at "
                   f"{_fmt_dt(worst.dt)} s).")
    for r in rows:
        if r.study == "c" and r.quantity == "drift_speed" and not r.checked:
            out.append(f"- Past the check, {r.method} at {_fmt_dt(r.dt)} s: " + (
                f"drift {_pct(r.error)} +- {100 * r.error_stderr:.1f} %"
                + (" (resolved)" if r.resolved else " (not resolved)")
                if math.isfinite(r.error) else "no seed finished")
                + ("" if r.status == "ok" else
                   f"; {r.status} ({r.note.split(';')[0].split(' (')[0]})") + ".")
    a = [r for r in rows if r.study == "a" and r.quantity == "restitution" and
         r.method == c.method and math.isfinite(r.error)]
    if a:
        top = max(a, key=lambda r: r.dt)
        out.append(f"- Single collisions with {c.method} at its largest dt there "
                   f"({_fmt_dt(top.dt)} s): restitution off by {100 * top.error:.2g} % "
                   f"({top.note.split(': ')[-1]}); the drift does not resolve it.")
    out.append("")
    return out


def write_report(rows: Sequence[Row], folder: str | Path, *, command: str,
                 wall_time: float, drift: DriftSetup = DRIFT,
                 trajectory: TrajectorySetup = TRAJECTORY,
                 engine: str | None = None) -> tuple[Path, Path, Path]:
    """Write accuracy.csv, accuracy.md and work_precision.png into ``folder``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    conclusion = conclude(rows)
    return (write_csv(rows, folder / "accuracy.csv"),
            write_markdown(rows, folder / "accuracy.md", command=command, wall_time=wall_time,
                           conclusion=conclusion, drift=drift, trajectory=trajectory,
                           engine=engine),
            write_plot(rows, folder / "work_precision.png"))


def read_csv(path: str | Path) -> list[Row]:
    """Rows written by :func:`write_csv`."""
    types = {f.name: f.type for f in fields(Row)}
    out = []
    with open(path, newline="") as fh:
        for rec in csv.DictReader(fh):
            kw = {}
            for k, v in rec.items():
                t = types[k]
                if "float" in t:
                    kw[k] = float(v) if v != "" else math.nan
                elif t.startswith("bool"):
                    kw[k] = None if v == "" else v == "true"
                elif "int" in t:
                    kw[k] = None if v == "" else int(v)
                else:
                    kw[k] = v
            out.append(Row(**kw))
    return out
