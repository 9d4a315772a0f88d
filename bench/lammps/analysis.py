# SPDX-License-Identifier: MIT
"""Observables of the cross-check, computed the same way from either code's snapshots.

Both codes are sampled at the same steps: a pair of snapshots (A at step s, B at s + burst)
every ``sample_every`` steps. From each pair:

- kinetic energy per sphere along x and y [J]: (1/2) m <v_x^2>, (1/2) m <v_y^2> at A
  (translation only; with no tangential forces nothing changes the spins);
- wall pressure [N/m]: the total normal force on the two side walls at A divided by their total
  length 2 L. The walls are undamped here, so the wall force is a function of the positions
  alone, F = (k_w / sqrt(d)) delta^(3/2) with delta = R - (width/2 - |x|): exactly the force
  either code applied at that step;
- collision rate [1/s per sphere]: pairs touching (centres closer than d) at B that did not touch
  at A, divided by (burst dt) and by the sphere count. Every contact lasting longer than
  burst dt is counted once, at its start; burst is far below a contact's duration.

Errors are standard errors of block means, one block per drive period (blocks of all repeats
pooled; the repeats start from different seeds).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Iterable, Iterator

import numpy as np
from scipy.spatial import cKDTree

from .workload import Workload

OBSERVABLES = ("ke_x", "ke_y", "wall_pressure", "collision_rate")
UNITS = {"ke_x": "J", "ke_y": "J", "wall_pressure": "N/m", "collision_rate": "1/s"}


@dataclass(frozen=True)
class Snapshot:
    """One sampled state: step, positions (n, 2) [m], velocities (n, 2) [m/s], rows in the
    order of the spheres (LAMMPS atom id - 1)."""
    step: int
    pos: np.ndarray
    vel: np.ndarray


def contact_codes(pos: np.ndarray, w: Workload) -> np.ndarray:
    """Sorted codes i * n + j (i < j) of the touching pairs (centres closer than d), with the
    periodic image along y."""
    n = len(pos)
    # cKDTree wraps every axis given a box: x gets a box three widths wide, so nothing wraps.
    pts = np.empty_like(pos)
    pts[:, 0] = pos[:, 0] + 0.5 * w.width
    pts[:, 1] = np.mod(pos[:, 1], w.length)
    pts[:, 1] = np.where(pts[:, 1] >= w.length, 0.0, pts[:, 1])
    tree = cKDTree(pts, boxsize=[3.0 * w.width, w.length])
    pairs = tree.query_pairs(w.diameter * (1.0 - 1e-12), output_type="ndarray")
    if len(pairs) == 0:
        return np.zeros(0, np.int64)
    i = pairs.min(axis=1).astype(np.int64)
    j = pairs.max(axis=1).astype(np.int64)
    return np.sort(i * n + j)


def wall_force(pos: np.ndarray, w: Workload) -> float:
    """Total normal force [N] of the two (undamped) side walls on the spheres at ``pos``."""
    overlap = w.radius - (0.5 * w.width - np.abs(pos[:, 0]))
    overlap = overlap[overlap > 0.0]
    return float(np.sum(w.k_w / math.sqrt(w.diameter) * overlap ** 1.5))


def pair_row(a: Snapshot, b: Snapshot, w: Workload) -> dict:
    """The observables of one snapshot pair (see the module docstring)."""
    n = len(a.pos)
    new = np.setdiff1d(contact_codes(b.pos, w), contact_codes(a.pos, w), assume_unique=True)
    return {
        "step": a.step,
        "ke_x": 0.5 * w.mass * float(np.mean(a.vel[:, 0] ** 2)),
        "ke_y": 0.5 * w.mass * float(np.mean(a.vel[:, 1] ** 2)),
        "wall_pressure": wall_force(a.pos, w) / (2.0 * w.length),
        "collision_rate": len(new) / ((b.step - a.step) * w.dt * n),
    }


def pair_rows(snapshots: Iterable[Snapshot], w: Workload, burst: int) -> list[dict]:
    """Rows of every consecutive (A, B) with B.step - A.step == burst; unpaired snapshots
    (a run's first and last) are skipped."""
    rows = []
    prev = None
    for snap in snapshots:
        if prev is not None and snap.step - prev.step == burst:
            rows.append(pair_row(prev, snap, w))
        prev = snap
    return rows


def read_lammps_dump(path: str) -> Iterator[Snapshot]:
    """Snapshots of a ``dump custom ... id x y vx vy`` text file (any atom order)."""
    with open(path) as fh:
        while True:
            line = fh.readline()
            if not line:
                return
            if not line.startswith("ITEM: TIMESTEP"):
                raise ValueError(f"{path}: expected 'ITEM: TIMESTEP', got {line!r}")
            step = int(fh.readline())
            fh.readline()  # ITEM: NUMBER OF ATOMS
            n = int(fh.readline())
            if not fh.readline().startswith("ITEM: BOX BOUNDS"):
                raise ValueError(f"{path}: expected 'ITEM: BOX BOUNDS' at step {step}")
            for _ in range(3):
                fh.readline()
            cols = fh.readline().split()[2:]
            if cols != ["id", "x", "y", "vx", "vy"]:
                raise ValueError(f"{path}: dump columns {cols}; expected id x y vx vy")
            text = [fh.readline() for _ in range(n)]
            data = np.array(" ".join(text).split(), dtype=np.float64).reshape(n, 5)
            order = np.argsort(data[:, 0])
            data = data[order]
            yield Snapshot(step, data[:, 1:3].copy(), data[:, 3:5].copy())


@dataclass(frozen=True)
class Estimate:
    """Mean with its standard error, from ``blocks`` block means."""
    mean: float
    error: float
    blocks: int


def block_estimates(rows: list[dict], w: Workload, sample_every: int,
                    first_step: int) -> dict[str, Estimate]:
    """Mean and standard error of each observable from block means, one block per drive
    period counted from ``first_step``. ``rows`` may pool several runs: give each run's rows
    a distinct ``run`` key."""
    per_period = round(1.0 / (w.frequency * w.dt))
    if per_period % sample_every:
        raise ValueError(f"sample_every = {sample_every} does not divide a drive period of "
                         f"{per_period} steps")
    blocks: dict[tuple, list[dict]] = {}
    for r in rows:
        key = (r.get("run", 0), (r["step"] - first_step) // per_period)
        blocks.setdefault(key, []).append(r)
    out = {}
    for name in OBSERVABLES:
        means = np.array([np.mean([r[name] for r in b]) for b in blocks.values()])
        k = len(means)
        err = float(np.std(means, ddof=1) / math.sqrt(k)) if k > 1 else math.nan
        out[name] = Estimate(float(np.mean(means)) if k else math.nan, err, k)
    return out


def agreement(a: Estimate, b: Estimate) -> float:
    """z = (a - b) / sqrt(err_a^2 + err_b^2)."""
    return (a.mean - b.mean) / math.hypot(a.error, b.error)


# ----------------------------------------------------------------------------- LAMMPS log

_LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms",
                   re.M)
_SECTION = re.compile(r"^(Pair|Bond|Kspace|Neigh|Comm|Output|Modify|Other)\s*\|"
                      r"\s*([0-9.eE+-]*)\s*\|\s*([0-9.eE+-]+)\s*\|", re.M)
_BUILDS = re.compile(r"^Neighbor list builds = (\d+)", re.M)
_CPU = re.compile(r"^([0-9.]+)% CPU use", re.M)


def parse_lammps_log(text: str) -> list[dict]:
    """Each run of a LAMMPS log: loop_time [s], procs, steps, atoms, sections {name: average
    time [s]} of the task timing breakdown, cpu_fraction (LAMMPS's "% CPU use" / 100: CPU time
    over wall time of the loop), neighbor_builds."""
    runs = []
    starts = [m.start() for m in _LOOP.finditer(text)] + [len(text)]
    for m, end in zip(_LOOP.finditer(text), starts[1:]):
        chunk = text[m.start():end]
        sections = {s.group(1): float(s.group(3)) for s in _SECTION.finditer(chunk)}
        builds = _BUILDS.search(chunk)
        cpu = _CPU.search(chunk)
        runs.append({"loop_time": float(m.group(1)), "procs": int(m.group(2)),
                     "steps": int(m.group(3)), "atoms": int(m.group(4)), "sections": sections,
                     "cpu_fraction": float(cpu.group(1)) / 100.0 if cpu else None,
                     "neighbor_builds": int(builds.group(1)) if builds else None})
    if not runs:
        raise ValueError("no 'Loop time of ...' line in the LAMMPS log: did the run fail?")
    return runs
