"""Observables computed from what the simulator samples and the contact events it records."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Estimate:
    """A mean with its standard error (same unit as the mean); n: number of blocks or samples."""
    mean: float
    stderr: float
    n: int

    def __str__(self) -> str:
        return f"{self.mean:.6g} +- {self.stderr:.2g}"


def drift_velocity(times: np.ndarray, mean_y: np.ndarray, *, blocks: int = 10) -> Estimate:
    """Mean velocity along the channel axis [m/s] from the sphere-averaged unwrapped y [m] sampled
    at ``times`` [s]: the slope over the whole span, with a standard error from ``blocks`` equal
    time blocks (block means are nearly independent once a block spans several drive periods)."""
    times = np.asarray(times, dtype=np.float64)
    mean_y = np.asarray(mean_y, dtype=np.float64)
    if len(times) < 2 or times[-1] <= times[0]:
        return Estimate(math.nan, math.nan, 0)
    mean = (mean_y[-1] - mean_y[0]) / (times[-1] - times[0])
    edges = np.linspace(times[0], times[-1], min(blocks, len(times) - 1) + 1)
    idx = np.unique(np.searchsorted(times, edges))
    idx = idx[idx < len(times)]
    if len(idx) < 3:
        return Estimate(float(mean), math.nan, 1)
    v = np.diff(mean_y[idx]) / np.diff(times[idx])
    return Estimate(float(mean), float(np.std(v, ddof=1) / math.sqrt(len(v))), len(v))


def post_collision_angles(wall_events: np.ndarray) -> np.ndarray:
    """Angle gamma [deg] of each velocity right after a side-wall collision, measured from the
    channel axis pointing against the drift (+y; the drift runs towards -y), in [0, 180]:
    gamma > 90 deg means moving with the drift. wall_events: (k, 5) rows
    (i, first step in contact, first step apart, vx, vy), or the simulator's (k, 7) rows that
    add the wall items (``Simulator.wall_events``)."""
    ev = np.asarray(wall_events)
    ev = ev.reshape(-1, ev.shape[-1] if ev.ndim == 2 else 5)
    return np.degrees(np.arctan2(np.abs(ev[:, 3]), ev[:, 4]))


def contact_durations(first_step: np.ndarray, end_step: np.ndarray, dt: float) -> np.ndarray:
    """Durations [s] of finished contacts from their first step in contact and first step
    apart."""
    return (np.asarray(end_step) - np.asarray(first_step)) * dt


def mean_estimate(values: np.ndarray) -> Estimate:
    """Plain mean with the standard error of independent samples."""
    values = np.asarray(values, dtype=np.float64)
    if len(values) == 0:
        return Estimate(math.nan, math.nan, 0)
    se = float(np.std(values, ddof=1) / math.sqrt(len(values))) if len(values) > 1 else math.nan
    return Estimate(float(values.mean()), se, len(values))
