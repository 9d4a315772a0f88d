# SPDX-License-Identifier: MIT
"""A sweep's CSV rows joined with their runs' scenes, and the seeds of each grid point pooled.

``drift`` is the paper's transport speed, -<v_y> [m/s] (positive: towards -y, the paper's drift
direction). phi/phi_c = spheres / the channel's capacity (21 per cell for the standard
geometry). A pooled value is the mean over seeds with the standard error across seeds (the
run's own block error when one seed ran).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

from ...engine.geometry import FACES, channel_geometry
from ...engine.scene import Scene
from ..spec import find_spec, load_spec
from ..store import read_rows


@dataclass(frozen=True)
class Run:
    """One ok CSV row with what its scene says: phi = spheres / capacity; passage width [m];
    observed: simulated time after the warm-up [s]."""
    values: dict
    seed: int
    row: dict
    phi: float
    passage_width: float
    observed: float

    def number(self, column: str) -> float:
        """The CSV cell ``column`` as a float (nan when empty)."""
        text = self.row.get(column, "")
        return float(text) if text not in ("", None) else math.nan


@dataclass(frozen=True)
class FaceShare:
    """The side-wall collisions of a grid point that ended on one face: count (summed over
    seeds), fraction of all its collisions, over_90: fraction above 90 deg (mean over seeds)
    and over_90_se."""
    count: int
    fraction: float
    over_90: float
    over_90_se: float


@dataclass
class Point:
    """A grid point with its seeds pooled. drift, drift_se [m/s] (-v_y); contact_duration,
    contact_duration_se [s]; gamma_over_90 [-] and its se; gamma_counts: summed histogram over
    GAMMA_BINS; contact_count: finished collisions per seed; wall_rate: side-wall collisions per
    sphere and simulated second after the warm-up; pair_rate: sphere-sphere collisions per
    sphere and simulated second (each collision counts for both spheres); complete: runs that reached their laps (or
    their fixed duration); passage_width [m]; faces: FaceShare by face name, None when a run
    of the point lacks the per-face columns (a CSV from before they existed); seed_drifts:
    each seed's -<v_y> [m/s]; kinetic_energy, kinetic_energy_se [J] per sphere;
    gamma_in_window [-] (the signed angle in GAMMA_WINDOW) and its se; signed_counts: summed
    histogram over SIGNED_GAMMA_BINS (None when a run lacks it; so are the others nan);
    faces_over_90, faces_over_90_se [-]: the share above 90 deg of the contacts that ended on
    a face of a tooth (long, short, corner, flat), the tips' left out, mean over seeds (nan
    without the per-face columns)."""
    values: dict
    phi: float
    spheres: int
    seeds: int
    complete: int
    drift: float
    drift_se: float
    contact_count: float
    contact_duration: float
    contact_duration_se: float
    gamma_over_90: float
    gamma_over_90_se: float
    gamma_counts: np.ndarray = field(repr=False)
    wall_rate: float
    passage_width: float
    faces: dict | None = None
    pair_rate: float = math.nan
    seed_drifts: tuple = ()
    kinetic_energy: float = math.nan
    kinetic_energy_se: float = math.nan
    gamma_in_window: float = math.nan
    gamma_in_window_se: float = math.nan
    signed_counts: np.ndarray | None = field(default=None, repr=False)
    faces_over_90: float = math.nan
    faces_over_90_se: float = math.nan


def load_runs(spec_name: str, csv_path: str | Path) -> tuple[list[Run], int]:
    """The ok rows of a sweep CSV joined with their scenes, and the number of rows that were
    not ok. Rows whose run_id the spec does not produce (another spec, an integrator
    override) are refused: a figure must come from its own spec."""
    spec = load_spec(find_spec(spec_name))
    rows = read_rows(csv_path)
    tasks = {t.run_id: t for t in spec.tasks()}
    for method, dt in {(r["method"], r["dt"]) for r in rows if r.get("method") and r.get("dt")}:
        tasks.update((t.run_id, t) for t in spec.tasks({"method": method, "dt": float(dt)}))
    runs, failed = [], 0
    for r in rows:
        if r["run_id"] not in tasks:
            raise ValueError(f"{csv_path}: run {r['run_id']} is not a run of spec {spec_name}")
        if r["status"] != "ok":
            failed += 1
            continue
        t = tasks[r["run_id"]]
        scene = Scene.from_dict(t.scene)
        geom = channel_geometry(scene.channel, scene.particles.radius)
        runs.append(Run(dict(t.values), t.seed, r, int(r["spheres"]) / geom.capacity,
                        scene.channel.passage_width, float(r["sim_time"]) - t.length.warmup))
    return runs, failed


def _pooled(values: Sequence[float], own_se: Sequence[float]) -> tuple[float, float]:
    """Mean over seeds and its standard error (the one run's own error for a single seed)."""
    kept = [(x, se) for x, se in zip(values, own_se) if math.isfinite(x)]
    if not kept:
        return math.nan, math.nan
    if len(kept) == 1:
        return float(kept[0][0]), float(kept[0][1])
    v = np.array([x for x, _ in kept])
    return float(v.mean()), float(v.std(ddof=1) / math.sqrt(len(v)))


def pool(runs: Sequence[Run], keys: Sequence[str]) -> list[Point]:
    """One Point per distinct value of ``keys``, in the order of first appearance."""
    groups: dict[tuple, list[Run]] = {}
    for run in runs:
        groups.setdefault(tuple(run.values[k] for k in keys), []).append(run)
    points = []
    for key, group in groups.items():
        drift, drift_se = _pooled([-r.number("drift_speed") for r in group],
                                  [r.number("drift_stderr") for r in group])
        dur, dur_se = _pooled([r.number("contact_duration") for r in group],
                              [r.number("contact_duration_stderr") for r in group])
        g90 = [r.number("gamma_over_90") for r in group]
        gamma_over_90, g90_se = _pooled(g90, [math.nan] * len(group))
        counts = np.sum([json.loads(r.row["gamma_histogram"]) for r in group], axis=0)
        none = [math.nan] * len(group)
        ke, ke_se = _pooled([r.number("kinetic_energy") for r in group], none)
        window, window_se = _pooled([r.number("gamma_in_window") for r in group], none)
        signed = None if any(not r.row.get("signed_gamma_histogram") for r in group) else \
            np.sum([json.loads(r.row["signed_gamma_histogram"]) for r in group], axis=0)
        faces, faces_se = _pooled([_share_leaving_out(r, ("tip",)) for r in group], none)
        points.append(Point(
            values=dict(zip(keys, key)), phi=float(np.mean([r.phi for r in group])),
            spheres=int(group[0].row["spheres"]), seeds=len(group),
            complete=sum(r.row["stop"] in ("laps", "duration") for r in group),
            drift=drift, drift_se=drift_se,
            contact_count=float(np.mean([r.number("contact_count") for r in group])),
            contact_duration=dur, contact_duration_se=dur_se,
            gamma_over_90=gamma_over_90, gamma_over_90_se=g90_se, gamma_counts=counts,
            wall_rate=float(counts.sum() / sum(int(r.row["spheres"]) * r.observed
                                               for r in group)),
            passage_width=group[0].passage_width, faces=_face_shares(group, int(counts.sum())),
            seed_drifts=tuple(-r.number("drift_speed") for r in group),
            pair_rate=float(2 * np.nansum([r.number("contact_count") for r in group])
                            / sum(int(r.row["spheres"]) * r.observed for r in group)),
            kinetic_energy=ke, kinetic_energy_se=ke_se, gamma_in_window=window,
            gamma_in_window_se=window_se, signed_counts=signed, faces_over_90=faces,
            faces_over_90_se=faces_se))
    return points


def _has_faces(run: Run) -> bool:
    """Whether the run's row has the per-face columns (a CSV from before them has not)."""
    return all(run.row.get(f"wall_collisions_{f}", "") not in ("", None) for f in FACES)


def _share_leaving_out(run: Run, left_out: Sequence[str]) -> float:
    """One run's share above 90 deg of the side-wall contacts that did not end on a face in
    ``left_out`` (nan without the per-face columns)."""
    if not _has_faces(run):
        return math.nan
    kept = [(int(run.row[f"wall_collisions_{f}"]), run.number(f"gamma_over_90_{f}"))
            for f in FACES if f not in left_out]
    n = sum(c for c, _ in kept)
    return sum(c * g for c, g in kept if c) / n if n else math.nan


def _face_shares(group: Sequence[Run], total: int) -> dict | None:
    """FaceShare per face of the runs of one point, or None if a run has no per-face cells."""
    if not all(_has_faces(r) for r in group):
        return None
    out = {}
    for f in FACES:
        n = sum(int(r.row[f"wall_collisions_{f}"]) for r in group)
        share, se = _pooled([r.number(f"gamma_over_90_{f}") for r in group],
                            [math.nan] * len(group))
        out[f] = FaceShare(n, n / total if total else math.nan, share, se)
    return out
