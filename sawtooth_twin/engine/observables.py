# SPDX-License-Identifier: MIT
"""Observables: the estimators of what the simulator samples and the contact events it records,
and the table of a run's observables (``OBSERVABLES``: name, unit, what it needs, the sweep
column). Adding an observable is one entry in the table, plus its estimator if it needs one.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Callable

import numpy as np

from .geometry import FACES

if TYPE_CHECKING:  # a type only: the simulator imports the estimators here
    from .simulator import Simulator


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


def signed_post_collision_angles(wall_events: np.ndarray, sides: np.ndarray) -> np.ndarray:
    """Angle gamma [deg] in [0, 360) of each velocity right after a side-wall collision, from
    the channel axis pointing against the drift (+y), turning towards the channel's inside
    from the wall that was hit: 90 deg leads straight away from that wall, 180 deg with the
    drift, 270 deg back into the wall's side. This is the paper's signed scale (Fig 1b, Fig
    5's caption): leaving a long face (18 deg off the axis, beta = 72 deg) a sphere moves
    within [18, 198] deg, and the caption's "between 90 and 198 degrees" is the part of that
    along the drift. The folded angle of :func:`post_collision_angles` is min(gamma, 360 -
    gamma). wall_events: the rows of :func:`post_collision_angles`; sides: +1 where the
    contact was with the right wall (x > 0), -1 with the left (``ChannelGeometry.
    contact_sides``)."""
    ev = np.asarray(wall_events)
    ev = ev.reshape(-1, ev.shape[-1] if ev.ndim == 2 else 5)
    away = -np.asarray(sides, dtype=np.float64) * ev[:, 3]  # velocity away from the wall hit
    return np.degrees(np.arctan2(away, ev[:, 4])) % 360.0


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


# ----------------------------------------------------------------------------- the table

GAMMA_BINS = np.linspace(0.0, 180.0, 19)  # [deg] the histogram of post-collision angles
SIGNED_GAMMA_BINS = np.linspace(0.0, 360.0, 37)  # [deg] the same on the signed scale
# [deg] Fig 5's caption: "values of gamma between 90 and 198 degrees make the particles go
# into the direction of the average drift" (198 = 270 - beta: along the long face)
GAMMA_WINDOW = (90.0, 198.0)


@dataclass(frozen=True)
class Measured:
    """What a finished run measured after its warm-up, computed once for all observables:
    drift (Estimate [m/s]), gamma [deg] (folded, [0, 180]), signed_gamma [deg] (the signed
    scale, [0, 360)) and faces (names of ``geometry.FACES``) of the side-wall collisions,
    contacts (Estimate [s] of the sphere-sphere contact durations), kinetic_energy [J]: the
    mean translational kinetic energy per sphere in the container frame."""

    drift: Estimate
    gamma: np.ndarray
    signed_gamma: np.ndarray
    faces: np.ndarray
    contacts: Estimate
    kinetic_energy: float


@dataclass(frozen=True)
class Observable:
    """One observable of a run, a column of the sweep CSVs: ``name``, ``unit``, ``needs``
    (what the run records for it: ``samples``, the sphere-mean y every sample_interval;
    ``wall events``, the side-wall contacts; ``pair events``, the sphere-sphere contacts),
    ``value`` of the run's :class:`Measured` (NaN where undefined) and what it means."""

    name: str
    unit: str
    needs: str
    value: Callable[[Measured], Any]
    meaning: str


def _share_over_90(gamma: np.ndarray) -> float:
    """Fraction of post-collision angles [deg] above 90 deg (NaN for none)."""
    return float(np.mean(gamma > 90.0)) if len(gamma) else math.nan


def _share_in_window(gamma: np.ndarray) -> float:
    """Fraction of signed post-collision angles [deg] inside GAMMA_WINDOW (NaN for none)."""
    lo, hi = GAMMA_WINDOW
    return float(np.mean((gamma >= lo) & (gamma <= hi))) if len(gamma) else math.nan


def _by_face(face: str) -> tuple[Observable, Observable]:
    return (Observable(f"wall_collisions_{face}", "", "wall events",
                       lambda m: len(m.gamma[m.faces == face]),
                       f"of the side-wall collisions, those that ended on the {face} face "
                       "(ChannelGeometry.contact_faces)"),
            Observable(f"gamma_over_90_{face}", "", "wall events",
                       lambda m: _share_over_90(m.gamma[m.faces == face]),
                       "the fraction of those above 90 deg"))


OBSERVABLES: tuple[Observable, ...] = (
    Observable("drift_speed", "m/s", "samples", lambda m: m.drift.mean,
               "mean v_y after the warm-up (negative: towards -y, the drift)"),
    Observable("drift_stderr", "m/s", "samples", lambda m: m.drift.stderr,
               "its standard error (10 time blocks)"),
    Observable("wall_collisions", "", "wall events", lambda m: len(m.gamma),
               "number of side-wall collisions after the warm-up"),
    Observable("gamma_over_90", "", "wall events", lambda m: _share_over_90(m.gamma),
               "fraction of their post-collision angles above 90 deg"),
    Observable("gamma_histogram", "", "wall events",
               lambda m: np.histogram(m.gamma, GAMMA_BINS)[0].tolist(),
               "their counts in GAMMA_BINS (10 deg wide, 0 to 180 deg), a JSON list"),
    Observable("gamma_in_window", "", "wall events",
               lambda m: _share_in_window(m.signed_gamma),
               "fraction of their signed post-collision angles in GAMMA_WINDOW (90 to 198 deg)"),
    Observable("signed_gamma_histogram", "", "wall events",
               lambda m: np.histogram(m.signed_gamma, SIGNED_GAMMA_BINS)[0].tolist(),
               "their signed angles counted in SIGNED_GAMMA_BINS (10 deg wide, 0 to 360 deg), "
               "a JSON list"),
    *(o for face in FACES for o in _by_face(face)),
    Observable("contact_count", "", "pair events", lambda m: m.contacts.n,
               "number of finished sphere-sphere contacts after the warm-up"),
    Observable("contact_duration", "s", "pair events", lambda m: m.contacts.mean,
               "their mean duration"),
    Observable("contact_duration_stderr", "s", "pair events", lambda m: m.contacts.stderr,
               "its standard error"),
    Observable("kinetic_energy", "J", "samples", lambda m: m.kinetic_energy,
               "mean translational kinetic energy per sphere (container frame)"),
)


def measure(sim: Simulator, since: float) -> Measured:
    """What ``sim``, a finished run, measured after ``since`` [s]."""
    gamma, faces = sim.post_collision_angles(since=since, by_face=True)
    ev = sim.wall_events
    ev = ev[ev[:, 2] * sim.dt >= since]  # the contacts post_collision_angles kept
    sides = sim.geometry.contact_sides(ev) if sim.geometry is not None else np.zeros(0)
    samples = sim.samples_since(since)
    kinetic = (float(np.mean(samples[:, 2])) / sim.scene.particles.count if len(samples)
               else math.nan)
    return Measured(drift=sim.drift_velocity(since=since), gamma=gamma,
                    signed_gamma=signed_post_collision_angles(ev, sides), faces=faces,
                    contacts=sim.mean_contact_duration(since=since), kinetic_energy=kinetic)


def observe(sim: Simulator, since: float) -> dict[str, Any]:
    """Every observable of :data:`OBSERVABLES` of a finished run, after ``since`` [s]."""
    m = measure(sim, since)
    return {o.name: o.value(m) for o in OBSERVABLES}
