# SPDX-License-Identifier: MIT
"""The accuracy study's analysis, apart from running it: each study's rows from its tasks'
results, the comparison with the reference, and the conclusion (the cheapest setting within
the tolerance, ``FAST_INTEGRATOR``)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from ...engine.integrators import METHODS
from ...engine.scene import Scene
from .cases import (
    DRIFT,
    RESOLVED_SIGMAS,
    TOLERANCE,
    TRAJECTORY,
    CollisionCase,
    CollisionTask,
    DriftSetup,
    DriftTask,
    TrajectorySetup,
    TrajectoryTask,
    checkpoint_dt,
    collision_cases,
    collision_limit,
    drift_dts,
    dt_range,
    fmt_dt,
    scene_limit,
    standard_scene,
    trajectory_scene,
    with_integrator,
)

# The cheapest integrator and dt that keep the standard scene's drift speed within 2 % of the
# reference (as far as the study can resolve it) and its single collisions' restitution within
# 2 %: docs/accuracy/accuracy.md, "Conclusion" (sawtooth-twin accuracy on the standard of
# issue 27, reading (c)). verlet at 9.71e-4 s keeps the drift too, but bends a sphere-wall
# bounce by 10 %. The figure sweeps use the same setting. Used by `sawtooth-twin sweep --fast`.
FAST_INTEGRATOR = {"method": "verlet", "dt": 2e-4}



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


@dataclass
class Study:
    """A study's tasks (each with ``run() -> dict``) and how its results become rows."""
    name: str
    tasks: list
    summarize: Callable[[Sequence[dict]], list[Row]]
    prepare: Callable[[], None] | None = None  # work for this process while the tasks run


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
                    note=f"gear5 at {fmt_dt(all_tasks[len(tasks) + 1].dt)} s against the "
                         f"reference, gear5 at {fmt_dt(ref_dt)} s: the reference's own "
                         "uncertainty")]
        for i, task in enumerate(tasks):
            pos = res[i]["positions"]
            err = _max_distance(pos, ref)
            rows.append(Row(study="b", quantity="position", method=task.method, dt=task.dt,
                            status="ok" if math.isfinite(err) else "error",
                            reference_stderr=floor, error=err,
                            resolved=bool(err > RESOLVED_SIGMAS * floor),
                            wall_time=res[i]["wall"], steps=res[i]["steps"],
                            note=f"against gear5 at {fmt_dt(ref_dt)} s"))
            if task.method in own:
                err_own = _max_distance(pos, own_pos[task.method])
                rows.append(Row(study="b", quantity="position_own", method=task.method,
                                dt=task.dt, error=err_own, wall_time=res[i]["wall"],
                                steps=res[i]["steps"],
                                note=f"against {task.method} at {fmt_dt(ref_dt)} s"))
        own_rows = [Row(study="b", quantity="reference_own", method=m, dt=ref_dt,
                        error=_max_distance(own_pos[m], ref),
                        note=f"{m} at {fmt_dt(ref_dt)} s against gear5 at the same dt")
                    for m in own]
        return rows + own_rows

    return Study("b", all_tasks, summarize)


def drift_study(dts: Mapping[str, Sequence[float]] | None = None, *,
                setup: DriftSetup = DRIFT, scene: Mapping[str, Any] | None = None,
                seeds: Sequence[int] | None = None) -> "Study":
    """Study c on ``scene`` (default: the standard scene); dts: {method: [dt, ...]} (default
    :func:`drift_dts`); the reference setting is added if missing. Runs past the check's
    limit are marked unchecked and run with the up-front check off."""
    scene = standard_scene() if scene is None else dict(scene)
    scene.pop("integrator", None)
    dts = {m: list(v) for m, v in (drift_dts(scene) if dts is None else dts).items()}
    ref_m, ref_dt = setup.reference
    if ref_dt not in dts.setdefault(ref_m, []):
        dts[ref_m].insert(0, ref_dt)
    limits = {m: scene_limit(scene, m) for m in dts}
    seeds = tuple(range(setup.seeds)) if seeds is None else tuple(seeds)
    spheres = Scene.from_dict(with_integrator(scene, ref_m, ref_dt)).particles.count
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
    collisions_checked: bool   # study a ran, and the restitution criterion was applied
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


# A study-a dt stands for a study-c dt up to this factor below it (the two grids differ).
GRID_SLACK = 0.95


def collision_error(rows: Sequence[Row], method: str, dt: float) -> float:
    """The largest single-collision restitution error (study a, relative) of ``method`` at
    every study-a dt up to the first one at or above GRID_SLACK x ``dt``: the worst the
    contact law is bent at this setting. nan when study a did not reach that far."""
    a = sorted((r for r in rows if r.study == "a" and r.quantity == "restitution"
                and r.method == method), key=lambda r: r.dt)
    worst = 0.0
    for r in a:
        worst = max(worst, r.error) if math.isfinite(r.error) else math.inf
        if r.dt >= GRID_SLACK * dt:
            return worst
    return math.nan


def drift_chain(drift: Sequence[Row], method: str, tolerance: float = TOLERANCE) -> list[Row]:
    """The checked study-c settings of ``method``, finest first, up to the first whose drift
    :func:`accepted` refuses: those whose drift holds at their dt and every finer one."""
    out = []
    for r in sorted((r for r in drift if r.method == method and r.checked), key=lambda r: r.dt):
        if not accepted(r, tolerance):
            break
        out.append(r)
    return out


def conclude(rows: Sequence[Row], *, tolerance: float = TOLERANCE,
             baseline: tuple = ("gear5", 1e-5)) -> Conclusion | None:
    """The cheapest (smallest wall time per simulated second) checked setting of study c whose
    drift passes :func:`accepted` at its dt and at every finer checked dt of its integrator,
    and, when study a ran, whose single collisions keep their restitution within
    ``tolerance`` (:func:`collision_error`): the contacts' constants are set from the
    restitution they give, so a step that changes it changes the model, whether or not the
    drift resolves it. None without a study c."""
    drift = [r for r in rows if r.study == "c" and r.quantity == "drift_speed"]
    if not drift:
        return None
    with_a = any(r.study == "a" and r.quantity == "restitution" for r in rows)
    passing = []
    for m in sorted({r.method for r in drift}):
        for r in drift_chain(drift, m, tolerance):
            if with_a and not collision_error(rows, m, r.dt) <= tolerance:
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
                      collisions_checked=with_a,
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


