# SPDX-License-Identifier: MIT
"""Sweep specs: a grid of scenes, several seeds each (the runs of a sweep, see ``sweep.py``).

A sweep spec is YAML (or a dict), in the scene's units (SI, degrees only in ``_deg`` keys)::

    name: example                 # optional label (default: the spec file's stem)
    description: free text        # optional
    scene: standard               # a file in config/scenes, a path (relative to the spec
                                  # first), or an inline scene mapping
    # scenes: [paper_table1, standard]  # or instead: several such scenes, the slowest axis
                                  #   (its CSV column ``scene`` holds each run's name)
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

The keys of a run's CSV row are the swept values (one column per dotted key), ``seed`` and
``run_id``, a hash of the run's complete scene and run length, so a resumed sweep skips exactly
the runs already in the CSV and redoes a run whose scene or length changed. The spec is checked
before anything runs: unknown spec keys, bad lists, seeds or run lengths raise
:class:`SpecError` naming the key and what is allowed, and the scene of the first run is built,
so an unknown scene key fails at once with the scene's own message; a later grid point whose
scene is refused becomes a ``scene_error`` row (``protocol.py``). ``integrator`` overrides
method/dt of every run (the hook for cheaper settings); method and dt are in the row and in
``run_id``.
"""
from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import yaml

from ..checks import positive_number
from ..engine.observables import OBSERVABLES
from ..engine.scene import Scene
from ..errors import SceneError
from ..resources import YamlLoader, find_config, find_scene

# What a run's row holds besides its keys: the run's own columns, the observables of
# engine.observables.OBSERVABLES in their order, then its timing.
RUN_COLUMNS = ("spheres", "method", "dt", "sim_time", "laps", "stop")
TIMING_COLUMNS = ("setup_time", "wall_time")
OBSERVABLE_COLUMNS = (*RUN_COLUMNS, *(o.name for o in OBSERVABLES), *TIMING_COLUMNS)
_TOP_KEYS = ("name", "description", "scene", "scenes", "set", "grid", "zip", "seeds", "run",
             "columns")
SCENE_AXIS = "scene"  # the key of the ``scenes`` axis in a run's values and its CSV column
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
        """The run length as the spec file writes it."""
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
    of (dotted key, values) varied together, the ``scenes`` axis first as (SCENE_AXIS, names);
    ``bases``: the scene dict of each such name ({} without ``scenes``: then ``base``);
    ``seeds`` None means the base scene's seed."""
    name: str
    base: dict = field(compare=False)
    fixed: dict = field(compare=False)
    axes: tuple
    seeds: tuple | None
    length: RunLength
    columns: tuple
    bases: dict = field(default_factory=dict, compare=False)

    @property
    def swept_keys(self) -> list[str]:
        """The dotted scene keys the spec varies, in its order."""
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
        bases = {name: apply_changes(b, self.fixed) for name, b in self.bases.items()}
        base = apply_changes(self.base, self.fixed)
        seeds = self.seeds if self.seeds is not None else (int(base.get("seed", 0)),)
        out, seen = [], {}
        for point in self.points():
            changes = {k: v for k, v in point.items() if k != SCENE_AXIS}
            scene = apply_changes(bases[point[SCENE_AXIS]] if self.bases else base,
                                  {**changes, **override})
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
        data = yaml.load(path.read_text(), Loader=YamlLoader)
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
    if ("scene" in data) == ("scenes" in data):
        raise SpecError("give exactly one of scene (a file in config/scenes, a path, or an "
                        "inline scene mapping) or scenes (a list of such names or paths)")
    names = _scene_names(data.get("scenes")) if "scenes" in data else ()
    bases = {n: _base_scene(n, base_dir) for n in names}
    base = bases[names[0]] if names else _base_scene(data.get("scene"), base_dir)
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
        if key in ("seed", SCENE_AXIS):
            raise SpecError(f"{key} cannot be swept in grid or zip; use "
                            + ("seeds: N or [list]" if key == "seed" else "scenes: [list]"))
    for key in ("seed", SCENE_AXIS):
        if key in fixed:
            raise SpecError(f"{key} cannot be set in set; use "
                            + ("seeds: N or [list]" if key == "seed" else "scene or scenes"))
    if names:
        axes = (((SCENE_AXIS, names),), *axes)
    spec = SweepSpec(name=label, base=base, fixed=dict(fixed), axes=axes,
                     seeds=_seeds(data.get("seeds")), length=_run_length(data.get("run")),
                     columns=_columns(data.get("columns")), bases=bases)
    # the first run of every scene: a key one of them lacks fails at once
    firsts: dict = {}
    for t in spec.tasks():
        firsts.setdefault(dict(t.values).get(SCENE_AXIS), t)
    for first in firsts.values():
        try:
            scene = Scene.from_dict(first.scene)
        except SceneError as exc:
            raise SpecError(f"the scene of the first run {dict(first.values) or ''} is "
                            f"refused: {exc}") from exc
    if spec.length.laps is not None and scene.channel is None:
        raise SpecError("run.laps needs a channel (laps are counted along its period); "
                        "give run.duration for a scene without one")
    return spec


def _scene_names(scenes: Any) -> tuple:
    if (not isinstance(scenes, list) or not scenes
            or not all(isinstance(n, str) and n for n in scenes)):
        raise SpecError(f"scenes = {scenes!r}; allowed: a non-empty list of scene names (files "
                        "in config/scenes) or paths")
    if len(set(scenes)) != len(scenes):
        raise SpecError(f"scenes = {scenes} lists a scene twice; allowed: distinct names")
    return tuple(scenes)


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
    data = yaml.load(path.read_text(), Loader=YamlLoader)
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
    return positive_number(f"run.{key}", block[key], zero=zero, error=SpecError)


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



def find_spec(name_or_path: str | Path) -> Path:
    """A sweep spec: an existing path, or the name (with or without .yaml) of a file in
    ``config/sweeps``."""
    try:
        return find_config(name_or_path, "sweeps", "sweep spec")
    except SceneError as exc:
        raise SpecError(str(exc)) from None


def scene_data(name_or_path: str | Path = "standard") -> dict:
    """A scene file (a path or a name in config/scenes) as a plain dict, its numbers read as
    scene files are (YAML 1.2)."""
    return yaml.load(find_scene(name_or_path).read_text(), Loader=YamlLoader)
