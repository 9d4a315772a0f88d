"""Sweeps: a grid of scenes, several seeds each, run on Dask into one tidy CSV that resumes.

A sweep spec is YAML (or a dict), in the scene's units (SI, degrees only in ``_deg`` keys)::

    name: example                 # optional label (default: the spec file's stem)
    description: free text        # optional
    scene: standard               # a file in config/scenes, a path (relative to the spec
                                  # first), or an inline scene mapping
    set:                          # optional fixed changes, dotted scene keys; null deletes
      channel.cells: 4            #   a key or a block (drive: null, particles.count: null)
    grid:                         # cartesian product of these lists, in this order
      particles.fill: [0.2, 0.6]
      drive.frequency: {linspace: [5.0, 8.0, 4]}  # or {geomspace: [start, stop, num]}
    zip:                          # optional: equal-length lists varied together, one axis of
      drive.amplitude: [0.005, 0.0075]            #   the product (a mapping, or a list of
      channel.alpha_deg: [0.0, 10.0]              #   mappings for several paired groups)
    seeds: 3                      # a count (seeds 0, 1, 2) or a list [0, 4, 7]; sets the
                                  #   scene's seed (default: the base scene's seed)
    run:
      duration: 5.0               # simulated seconds, warm-up included; or instead:
      # laps: 4                   #   stop at the first check where the mean over spheres of
      # max_duration: 600.0       #   |unwrapped y - initial y| / period >= laps, at the latest
      # check_every: 1.0          #   after max_duration [s]; checked every check_every [s]
                                  #   and at max_duration (see ``check_steps``)
      warmup: 1.0                 # [s] left out of every observable (default 0)
    columns: [drift_speed, drift_stderr, laps]  # optional subset of OBSERVABLE_COLUMNS

A run is built with ``Scene.from_dict`` and run by a :class:`Simulator`; the keys of its CSV row
are the swept values (one column per dotted key), ``seed`` and ``run_id``, a hash of the run's
complete scene and run length, so a resumed sweep skips exactly the runs already in the CSV and
redoes a run whose scene or length changed. Then ``status`` (``ok``, ``unstable``: refused by
the time-step check or caught diverging, ``scene_error``: the scene was refused, ``error``: any
other exception, a bug) with its one-line ``message``; a failed run is a row, not a crash. The
observables (empty where a run failed; ``nan`` where undefined, e.g. no wall collision):

===================== ==============================================================
spheres               number of spheres
method, dt            integrator and time step [s] actually used
sim_time              simulated time [s] at the end (failure time for ``unstable``)
laps                  mean over spheres of |unwrapped y displacement| / channel period
stop                  what ended the run: ``duration``, ``laps`` or ``max_duration``
                      (``laps`` also when the target is first met at the cap's own check)
drift_speed           mean v_y [m/s] after the warm-up (negative: towards -y, the drift)
drift_stderr          its standard error [m/s] (10 time blocks)
wall_collisions       number of side-wall collisions after the warm-up
gamma_over_90         fraction of their post-collision angles above 90 deg
gamma_histogram       their counts in GAMMA_BINS (10 deg wide, 0 to 180 deg), a JSON list
wall_collisions_FACE  of them, those that ended on FACE (long, short, tip, corner, flat: see
                      ``ChannelGeometry.contact_faces``), and ``gamma_over_90_FACE`` the
                      fraction of those above 90 deg
contact_count         number of finished sphere-sphere contacts after the warm-up
contact_duration      their mean duration [s], and ``contact_duration_stderr`` [s]
setup_time            wall time [s] to build the Simulator (compile or cache load included)
wall_time             wall time [s] of the run itself
===================== ==============================================================

Rows are appended as runs finish, one flushed line each; a half-written last line (a killed
sweep) is cut off on resume. The spec is checked before anything runs: unknown spec keys, bad
lists, seeds or run lengths raise :class:`SpecError` naming the key and what is allowed, and the
scene of the first run is built, so an unknown scene key fails at once with the scene's own
message; a later grid point whose scene is refused becomes a ``scene_error`` row.

Runs are Dask tasks: a ``LocalCluster`` of single-threaded worker processes (one per core by
default) or the workers of an existing scheduler (``scheduler="tcp://host:8786"``; the package
must be importable on them). Each worker compiles a kernel once per Plan (integrator and which
blocks exist) and numba caches it on disk: grids over ``particles.fill`` change N, not the
kernel, except that a single sphere has no pair code. ``integrator`` overrides method/dt of every
run (the hook for cheaper settings); method and dt are in the row and in ``run_id``.
"""
from __future__ import annotations

import csv
import hashlib
import io
import itertools
import json
import math
import os
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np
import yaml

from ..errors import SceneError, SimulationUnstable
from ..engine.geometry import FACES
from ..resources import config_dirs, find_scene
from ..engine.scene import Scene
from ..resources import YamlLoader as SceneLoader  # YAML 1.2 floats (1.0e4) exactly as scene files
from ..engine.simulator import Simulator

# per face of the side walls: collisions that ended on it, and the fraction above 90 deg
FACE_COLUMNS = tuple(f"{c}_{f}" for f in FACES for c in ("wall_collisions", "gamma_over_90"))
OBSERVABLE_COLUMNS = ("spheres", "method", "dt", "sim_time", "laps", "stop", "drift_speed",
                      "drift_stderr", "wall_collisions", "gamma_over_90", "gamma_histogram",
                      *FACE_COLUMNS, "contact_count", "contact_duration",
                      "contact_duration_stderr", "setup_time", "wall_time")
GAMMA_BINS = np.linspace(0.0, 180.0, 19)  # [deg]
STATUSES = ("ok", "unstable", "scene_error", "error")
_TOP_KEYS = ("name", "description", "scene", "set", "grid", "zip", "seeds", "run", "columns")
_RUN_KEYS = ("duration", "laps", "max_duration", "warmup", "check_every")
_RANGES = ("linspace", "geomspace")


class SpecError(SceneError):
    """A sweep spec asks for something a sweep cannot do; the message names the key."""


# ----------------------------------------------------------------------------- dotted keys

def apply_changes(scene: Mapping[str, Any], changes: Mapping[str, Any]) -> dict:
    """A deep copy of the scene dict with dotted keys set (``{"drive.frequency": 6.0}``);
    a value of ``None`` deletes the key or block. Missing blocks are created."""
    out = json.loads(json.dumps(scene))  # deep copy, and a check that it is plain data
    for key, value in changes.items():
        parts = key.split(".")
        if not all(parts):
            raise SpecError(f"{key!r} is not a dotted scene key (e.g. particles.fill)")
        node = out
        for i, part in enumerate(parts[:-1]):
            child = node.get(part)
            if child is None:
                if value is None:
                    break  # deleting below an absent block: nothing to do
                child = node[part] = {}
            if not isinstance(child, dict):
                raise SpecError(f"{key}: {'.'.join(parts[:i + 1])} is {child!r}, not a block "
                                "of keys")
            node = child
        else:
            if value is None:
                node.pop(parts[-1], None)
            else:
                node[parts[-1]] = value
    return out


# ----------------------------------------------------------------------------- the spec

@dataclass(frozen=True)
class RunLength:
    """How long each run goes: ``duration`` [s], or ``laps`` with ``max_duration`` [s] checked
    every ``check_every`` [s]; ``warmup`` [s] is left out of the observables."""
    duration: float | None = None
    laps: float | None = None
    max_duration: float | None = None
    warmup: float = 0.0
    check_every: float = 1.0

    def as_dict(self) -> dict:
        if self.laps is None:
            return {"duration": self.duration, "warmup": self.warmup}
        return {"laps": self.laps, "max_duration": self.max_duration, "warmup": self.warmup,
                "check_every": self.check_every}


@dataclass(frozen=True)
class RunTask:
    """One run of a sweep: its swept values (key, value) pairs, seed, scene dict and length."""
    run_id: str
    values: tuple
    seed: int
    scene: dict = field(compare=False)
    length: RunLength


@dataclass(frozen=True)
class SweepSpec:
    """A parsed sweep spec (see the module docstring). ``axes``: tuple of groups, each a tuple
    of (dotted key, values) varied together; ``seeds`` None means the base scene's seed."""
    name: str
    base: dict = field(compare=False)
    fixed: dict = field(compare=False)
    axes: tuple
    seeds: tuple | None
    length: RunLength
    columns: tuple

    @property
    def swept_keys(self) -> list[str]:
        return [key for group in self.axes for key, _ in group]

    @property
    def fieldnames(self) -> list[str]:
        """The CSV header: swept keys, seed, run_id, status, message, chosen observables."""
        return [*self.swept_keys, "seed", "run_id", "status", "message", *self.columns]

    def points(self) -> list[dict]:
        """Every grid point as {dotted key: value}, in product order (the first axis slowest)."""
        groups = [[dict((key, values[i]) for key, values in group)
                   for i in range(len(group[0][1]))] for group in self.axes]
        return [dict(itertools.chain.from_iterable(p.items() for p in combo))
                for combo in itertools.product(*groups)]

    def tasks(self, integrator: Mapping[str, Any] | None = None) -> list[RunTask]:
        """Every run, seeds innermost. ``integrator``: {method, dt} applied to every run after
        the grid (refused if the grid sweeps the same key)."""
        override = {f"integrator.{k}": v for k, v in (integrator or {}).items() if v is not None}
        for key in override:
            if key.split(".", 1)[1] not in ("method", "dt"):
                raise SpecError(f"integrator override {key!r}; allowed: method, dt")
            if key in self.swept_keys:
                raise SpecError(f"the integrator override sets {key}, which the grid sweeps")
        base = apply_changes(self.base, self.fixed)
        seeds = self.seeds if self.seeds is not None else (int(base.get("seed", 0)),)
        out, seen = [], {}
        for point in self.points():
            scene = apply_changes(base, {**point, **override})
            for seed in seeds:
                scene_s = {**scene, "seed": seed}
                rid = run_id(scene_s, self.length)
                values = tuple(point.items())
                if rid in seen:
                    raise SpecError(f"runs {dict(seen[rid])} and {dict(values)} (seed {seed}) "
                                    "are the same scene; remove the duplicate value")
                seen[rid] = values
                out.append(RunTask(rid, values, seed, scene_s, self.length))
        return out


def run_id(scene: Mapping[str, Any], length: RunLength) -> str:
    """A short hash of everything that determines a run's row: its scene dict and length."""
    text = json.dumps({"scene": scene, "run": length.as_dict()}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def load_spec(path: str | Path) -> SweepSpec:
    """Read and check a sweep spec file (YAML)."""
    path = Path(path)
    try:
        data = yaml.load(path.read_text(), Loader=SceneLoader)
    except OSError as exc:
        raise SpecError(f"cannot read sweep spec {path}: {exc.strerror}") from exc
    except yaml.YAMLError as exc:
        raise SpecError(f"{path}: not valid YAML: {exc}") from exc
    return parse_spec(data if data is not None else {}, name=path.stem, base_dir=path.parent)


def parse_spec(data: Mapping[str, Any], *, name: str = "sweep",
               base_dir: Path | None = None) -> SweepSpec:
    """Check a spec mapping; relative scene paths are looked up in ``base_dir`` first."""
    if not isinstance(data, Mapping):
        raise SpecError(f"a sweep spec is a mapping with keys {', '.join(_TOP_KEYS)}, "
                        f"got {type(data).__name__}")
    unknown = [k for k in data if k not in _TOP_KEYS]
    if unknown:
        raise SpecError(f"sweep spec: unknown key {unknown[0]!r}; allowed keys: "
                        f"{', '.join(_TOP_KEYS)}")
    label = data.get("name", name)
    if not isinstance(label, str) or not label:
        raise SpecError(f"name must be a non-empty string, got {label!r}")
    base = _base_scene(data.get("scene"), base_dir)
    fixed = data.get("set") or {}
    if not isinstance(fixed, Mapping) or not all(isinstance(k, str) for k in fixed):
        raise SpecError("set: expected a mapping of dotted scene keys to values, e.g. "
                        "{channel.cells: 4}")
    fixed = _plain(fixed, "set")
    axes = _axes(data.get("grid"), data.get("zip"))
    swept = [key for group in axes for key, _ in group]
    for key in swept:
        if key in fixed:
            raise SpecError(f"{key} is both in set and swept; keep one")
        if key == "seed":
            raise SpecError("seed cannot be swept in grid or zip; use seeds: N or [list]")
    if "seed" in fixed:
        raise SpecError("seed cannot be set in set; use seeds: N or [list]")
    spec = SweepSpec(name=label, base=base, fixed=dict(fixed), axes=axes,
                     seeds=_seeds(data.get("seeds")), length=_run_length(data.get("run")),
                     columns=_columns(data.get("columns")))
    first = spec.tasks()[0]
    try:
        scene = Scene.from_dict(first.scene)
    except SceneError as exc:
        raise SpecError(f"the scene of the first run {dict(first.values) or ''} is refused: "
                        f"{exc}") from exc
    if spec.length.laps is not None and scene.channel is None:
        raise SpecError("run.laps needs a channel (laps are counted along its period); "
                        "give run.duration for a scene without one")
    return spec


def _plain(data: Any, where: str) -> Any:
    """A deep copy that is plain JSON data (what run_id hashes and workers receive)."""
    try:
        return json.loads(json.dumps(data))
    except (TypeError, ValueError) as exc:
        raise SpecError(f"{where} holds a value that is not a number, string, list or "
                        f"mapping: {exc}") from exc


def _base_scene(scene: Any, base_dir: Path | None) -> dict:
    if scene is None:
        raise SpecError("scene is missing: a file in config/scenes, a path, or an inline scene "
                        "mapping")
    if isinstance(scene, Mapping):
        return _plain(scene, "scene")
    if not isinstance(scene, str):
        raise SpecError(f"scene must be a name, a path or a mapping, got {scene!r}")
    path = Path(scene)
    if base_dir is not None and not path.is_absolute() and (base_dir / path).is_file():
        path = base_dir / path
    else:
        try:
            path = find_scene(scene)
        except SceneError as exc:
            raise SpecError(f"scene: {exc}") from exc
    data = yaml.load(path.read_text(), Loader=SceneLoader)
    if not isinstance(data, Mapping):
        raise SpecError(f"scene file {path} does not hold a mapping")
    return _plain(data, str(path))


def _values(key: str, raw: Any, where: str) -> tuple:
    if isinstance(raw, Mapping):
        if len(raw) != 1 or next(iter(raw)) not in _RANGES:
            raise SpecError(f"{where}.{key}: a list of values, or one of "
                            f"{{linspace: [start, stop, num]}}, {{geomspace: [start, stop, num]}}")
        kind, args = next(iter(raw.items()))
        ok = (isinstance(args, list) and len(args) == 3
              and all(isinstance(a, (int, float)) and not isinstance(a, bool) for a in args)
              and isinstance(args[2], int) and args[2] >= 1)
        if not ok or (kind == "geomspace" and not (args[0] > 0 and args[1] > 0)):
            raise SpecError(f"{where}.{key}.{kind} = {args!r}; allowed: [start, stop, num] with "
                            f"num an integer >= 1" + (" and start, stop > 0"
                                                      if kind == "geomspace" else ""))
        raw = [float(v) for v in getattr(np, kind)(*args)]
    if not isinstance(raw, list) or not raw:
        raise SpecError(f"{where}.{key} must be a non-empty list of values, got {raw!r}")
    raw = _plain(raw, f"{where}.{key}")
    canon = [json.dumps(v, sort_keys=True) for v in raw]
    if len(set(canon)) != len(canon):
        dup = next(v for v, c in zip(raw, canon) if canon.count(c) > 1)
        raise SpecError(f"{where}.{key} lists {dup!r} twice; allowed: distinct values")
    return tuple(raw)


def _axes(grid: Any, zipped: Any) -> tuple:
    axes: list[tuple] = []
    if grid is not None:
        if not isinstance(grid, Mapping):
            raise SpecError("grid: expected a mapping of dotted scene keys to lists of values")
        axes += [((str(k), _values(str(k), v, "grid")),) for k, v in grid.items()]
    if zipped is not None:
        groups = [zipped] if isinstance(zipped, Mapping) else zipped
        if not isinstance(groups, list) or not all(isinstance(g, Mapping) and g for g in groups):
            raise SpecError("zip: expected a mapping of dotted scene keys to equal-length lists, "
                            "or a list of such mappings")
        for n, group in enumerate(groups):
            where = "zip" if isinstance(zipped, Mapping) else f"zip[{n}]"
            items = tuple((str(k), _values(str(k), v, where)) for k, v in group.items())
            lengths = {k: len(v) for k, v in items}
            if len(set(lengths.values())) != 1:
                raise SpecError(f"{where}: the lists must have equal lengths, got "
                                + ", ".join(f"{k}: {n}" for k, n in lengths.items()))
            axes.append(items)
    keys = [key for group in axes for key, _ in group]
    dup = next((k for k in keys if keys.count(k) > 1), None)
    if dup is not None:
        raise SpecError(f"{dup} is swept twice (grid and zip, or two zip groups); keep one")
    return tuple(axes)


def _seeds(seeds: Any) -> tuple | None:
    if seeds is None:
        return None
    if isinstance(seeds, int) and not isinstance(seeds, bool):
        if seeds < 1:
            raise SpecError(f"seeds = {seeds}; allowed: a count >= 1 or a list of integers >= 0")
        return tuple(range(seeds))
    if (isinstance(seeds, list) and seeds
            and all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seeds)):
        if len(set(seeds)) != len(seeds):
            raise SpecError(f"seeds = {seeds} repeats a seed; allowed: distinct integers >= 0")
        return tuple(seeds)
    raise SpecError(f"seeds = {seeds!r}; allowed: a count >= 1 or a list of integers >= 0")


def _positive(block: Mapping, key: str, *, zero: bool = False) -> float:
    value = block[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or value < 0 or (value == 0 and not zero):
        raise SpecError(f"run.{key} = {value!r}; allowed: a finite number "
                        f"{'>= 0' if zero else '> 0'}")
    return float(value)


def _run_length(run: Any) -> RunLength:
    if not isinstance(run, Mapping):
        raise SpecError("run is missing or not a mapping: give run.duration [s], or run.laps "
                        "with run.max_duration [s]; optional run.warmup [s]")
    unknown = [k for k in run if k not in _RUN_KEYS]
    if unknown:
        raise SpecError(f"run: unknown key {unknown[0]!r}; allowed keys: {', '.join(_RUN_KEYS)}")
    if ("duration" in run) == ("laps" in run):
        raise SpecError("run: give exactly one of duration [s] or laps (with max_duration [s])")
    warmup = _positive(run, "warmup", zero=True) if "warmup" in run else 0.0
    if "duration" in run:
        for key in ("max_duration", "check_every"):
            if key in run:
                raise SpecError(f"run.{key} belongs to run.laps; with run.duration give only "
                                "duration and warmup")
        duration = _positive(run, "duration")
        if warmup >= duration:
            raise SpecError(f"run.warmup = {warmup} must be shorter than run.duration = "
                            f"{duration}")
        return RunLength(duration=duration, warmup=warmup)
    if "max_duration" not in run:
        raise SpecError("run.laps needs run.max_duration [s], the cap on a run that drifts "
                        "slowly")
    length = RunLength(laps=_positive(run, "laps"), max_duration=_positive(run, "max_duration"),
                       warmup=warmup,
                       check_every=_positive(run, "check_every") if "check_every" in run else 1.0)
    if warmup >= length.max_duration:
        raise SpecError(f"run.warmup = {warmup} must be shorter than run.max_duration = "
                        f"{length.max_duration}")
    return length


def _columns(columns: Any) -> tuple:
    if columns is None:
        return OBSERVABLE_COLUMNS
    if not isinstance(columns, list) or not columns:
        raise SpecError("columns must be a non-empty list; allowed: "
                        f"{', '.join(OBSERVABLE_COLUMNS)}")
    for c in columns:
        if c not in OBSERVABLE_COLUMNS:
            raise SpecError(f"columns: unknown column {c!r}; allowed: "
                            f"{', '.join(OBSERVABLE_COLUMNS)}")
    if len(set(columns)) != len(columns):
        raise SpecError("columns lists a column twice")
    return tuple(columns)


# ----------------------------------------------------------------------------- one run

def _one_line(text: str) -> str:
    return " ".join(str(text).split())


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


def observe(sim: Simulator, warmup: float) -> dict[str, Any]:
    """The observables of a finished run, after ``warmup`` [s]."""
    drift = sim.drift_velocity(since=warmup)
    gamma, faces = sim.post_collision_angles(since=warmup, by_face=True)
    contacts = sim.mean_contact_duration(since=warmup)
    out = {"drift_speed": drift.mean, "drift_stderr": drift.stderr,
           "wall_collisions": len(gamma), "gamma_over_90": _share_over_90(gamma),
           "gamma_histogram": np.histogram(gamma, GAMMA_BINS)[0].tolist(),
           "contact_count": contacts.n, "contact_duration": contacts.mean,
           "contact_duration_stderr": contacts.stderr}
    for face in FACES:
        on = gamma[faces == face]
        out[f"wall_collisions_{face}"] = len(on)
        out[f"gamma_over_90_{face}"] = _share_over_90(on)
    return out


def _share_over_90(gamma: np.ndarray) -> float:
    """Fraction of post-collision angles [deg] above 90 deg (NaN for none)."""
    return float(np.mean(gamma > 90.0)) if len(gamma) else math.nan


def run_one(task: RunTask) -> dict[str, Any]:
    """Run one task and return its CSV row (all columns). Never raises: a failure is a row."""
    row: dict[str, Any] = {**dict(task.values), "seed": task.seed, "run_id": task.run_id}
    sim = None
    t0 = time.perf_counter()
    try:
        scene = Scene.from_dict(task.scene)
        row.update(spheres=scene.particles.count, method=scene.integrator.method,
                   dt=scene.integrator.dt)
        sim = Simulator(scene)
        y0 = sim.unwrapped_positions[:, 1]
        t1 = time.perf_counter()
        row["setup_time"] = t1 - t0
        stop = advance(sim, task.length)
        row["wall_time"] = time.perf_counter() - t1
        row.update(status="ok", message="", sim_time=sim.time, laps=laps_done(sim, y0),
                   stop=stop, **observe(sim, task.length.warmup))
    except SimulationUnstable as exc:
        row.update(status="unstable", message=_one_line(exc))
        if sim is not None:  # caught during the run, not refused up front
            row.update(sim_time=exc.time, wall_time=time.perf_counter() - t0 - row["setup_time"])
    except SceneError as exc:
        row.update(status="scene_error", message=_one_line(exc))
    except Exception as exc:  # a bug: report it in the row, keep the sweep going
        where = traceback.extract_tb(exc.__traceback__)[-1]
        row.update(status="error", message=_one_line(
            f"{type(exc).__name__}: {exc} ({Path(where.filename).name}:{where.lineno})"))
    return row


# ----------------------------------------------------------------------------- the CSV

def csv_cell(value: Any) -> str:
    """CSV text of a value: floats round-trip exactly (repr; numpy 2 would write np.float64(x)),
    booleans lower case, None empty, lists and mappings as JSON."""
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return str(bool(value)).lower()
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    if isinstance(value, (list, tuple, dict)):
        return json.dumps(value)
    return str(value)


def prepare_csv(path: Path, fieldnames: Sequence[str]) -> set[str]:
    """Make ``path`` ready to append to and return the run_ids already in it: a new file gets
    the header, a half-written last line is cut off, a header from another spec is refused.
    A file from before the per-face columns (FACE_COLUMNS) existed, that lacks only them, is
    rewritten with this header and those cells empty (not measured), so its runs resume."""
    path.parent.mkdir(parents=True, exist_ok=True)
    header = _csv_text(fieldnames)
    text = path.read_text() if path.exists() else ""
    if not text.endswith("\n"):
        text = text[:text.rfind("\n") + 1]  # drops a partial line (or a partial header)
    if not text:
        path.write_text(header + "\n")
        return set()
    if text != path.read_text():
        path.write_text(text)
    rows = list(csv.reader(io.StringIO(text)))
    gained = [c for c in fieldnames if c not in rows[0]]
    if rows[0] != list(fieldnames) and set(rows[0]) < set(fieldnames) \
            and set(gained) <= set(FACE_COLUMNS):
        _check_lengths(path, rows, len(rows[0]))
        rows = _add_columns(path, rows, fieldnames)
    if rows[0] != list(fieldnames):
        raise SpecError(f"{path} was written by another spec (its columns: {', '.join(rows[0])}; "
                        f"this spec's: {', '.join(fieldnames)}); choose another output file")
    rid = rows[0].index("run_id")
    _check_lengths(path, rows, len(fieldnames))
    return {row[rid] for row in rows[1:]}


def _check_lengths(path: Path, rows: list[list[str]], width: int) -> None:
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != width:
            raise SpecError(f"{path}, line {n}: {len(row)} fields, the header has "
                            f"{width}; the file is damaged (delete that line)")


def _add_columns(path: Path, rows: list[list[str]], fieldnames: Sequence[str]
                 ) -> list[list[str]]:
    """Rewrite ``path`` (atomically) with ``fieldnames`` as header; columns the old header
    lacks are empty. Returns the new rows."""
    old = rows[0]
    out = [list(fieldnames)] + [[dict(zip(old, r)).get(c, "") for c in fieldnames]
                                for r in rows[1:]]
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text("".join(_csv_text(r) + "\n" for r in out))
    os.replace(tmp, path)
    return out


def _csv_text(values: Iterable[str]) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="").writerow(values)
    return buf.getvalue()


def read_rows(path: str | Path) -> list[dict[str, str]]:
    """The rows of a sweep CSV as dicts of strings (complete lines only)."""
    text = Path(path).read_text()
    text = text[:text.rfind("\n") + 1]
    return list(csv.DictReader(io.StringIO(text)))


# ----------------------------------------------------------------------------- on Dask

@dataclass(frozen=True)
class SweepSummary:
    """What :func:`run_sweep` did: ``total`` runs in the spec, ``skipped`` already in the CSV,
    ``executed`` rows written now (by status in ``statuses``), ``lost``: one message per task
    Dask could not finish (a worker died; not written, so a rerun redoes it); ``wall_time`` [s].
    """
    path: Path
    total: int
    skipped: int
    executed: int
    lost: tuple
    statuses: dict
    wall_time: float


def default_workers() -> int:
    """One worker per core this process may use."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()


def run_sweep(spec: SweepSpec, out: str | Path, *, scheduler: str | None = None,
              workers: int | None = None, integrator: Mapping[str, Any] | None = None,
              progress: bool = True) -> SweepSummary:
    """Run every task of ``spec`` not yet in the CSV ``out`` and append their rows.

    scheduler: address of an existing Dask scheduler (``tcp://host:port``); else a LocalCluster
    of ``workers`` single-threaded processes (default: one per core) lives for this call.
    integrator: {method, dt} override for every run (the hook for cheaper settings).
    """
    from dask.distributed import Client, LocalCluster, as_completed
    from tqdm import tqdm

    if workers is not None and workers < 1:
        raise SpecError(f"workers = {workers}; allowed: an integer >= 1")
    t0 = time.perf_counter()
    out = Path(out)
    tasks = spec.tasks(integrator)
    fields = spec.fieldnames
    done = prepare_csv(out, fields)
    todo = [t for t in tasks if t.run_id not in done]
    statuses: dict[str, int] = {}
    lost: list[str] = []
    if todo:
        cluster = None
        if scheduler is None:
            cluster = LocalCluster(n_workers=workers or min(default_workers(), len(todo)),
                                   threads_per_worker=1, processes=True, dashboard_address=None)
        try:
            client = Client(cluster if cluster is not None else scheduler)
        except (OSError, ValueError) as exc:  # unreachable, or not an address
            if cluster is not None:
                cluster.close()
            raise SpecError(f"cannot reach the Dask scheduler {scheduler!r} (allowed: "
                            f"tcp://HOST:PORT of a running scheduler): {exc}") from exc
        try:
            futures = [client.submit(run_one, t, key=f"sweep-{t.run_id}", pure=False)
                       for t in todo]
            with open(out, "a", newline="") as fh, \
                    tqdm(total=len(todo), unit="run", disable=not progress, smoothing=0.1,
                         desc=f"{spec.name} ({len(done)} already in {out.name})") as bar:
                writer = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore",
                                        lineterminator="\n")
                for fut in as_completed(futures):
                    if fut.status != "finished":  # the worker died, or was cancelled
                        why = "cancelled" if fut.cancelled() else repr(fut.exception())
                        lost.append(_one_line(f"{fut.key}: {why}"))
                    else:
                        row = fut.result()
                        writer.writerow({k: csv_cell(v) for k, v in row.items()})
                        fh.flush()
                        statuses[row["status"]] = statuses.get(row["status"], 0) + 1
                    fut.release()
                    bar.update(1)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    return SweepSummary(path=out, total=len(tasks), skipped=len(tasks) - len(todo),
                        executed=sum(statuses.values()), lost=tuple(lost), statuses=statuses,
                        wall_time=time.perf_counter() - t0)


# ----------------------------------------------------------------------------- the command

def find_spec(name_or_path: str | Path) -> Path:
    """A sweep spec: an existing path, or the name (with or without .yaml) of a file in
    ``config/sweeps``."""
    path = Path(name_or_path)
    if path.is_file():
        return path
    stem = path.name[:-5] if path.name.endswith(".yaml") else path.name
    for d in config_dirs():
        if (d / "sweeps" / f"{stem}.yaml").is_file():
            return d / "sweeps" / f"{stem}.yaml"
    known = sorted({p.stem for d in config_dirs() for p in (d / "sweeps").glob("*.yaml")})
    raise SpecError(f"no sweep spec {str(name_or_path)!r}: not a file, and not one of the named "
                    f"specs {', '.join(known) or '(none installed)'}")
