# SPDX-License-Identifier: MIT
"""The readings of Table I the figures compare, and what every plot states about its runs.

The three readings (docs/reproduction/README.md, "Three readings"), each a scene in
``config/scenes`` and an entry of a sweep's ``scenes`` axis: (a) ``paper_table1``, Table I
literally; (b) ``table1_wall_decade``, the wall's damping a decade lower; (c) ``standard``, both
damping constants a decade lower. ``no_damping`` is the paper's undamped check. A label gives
the restitutions of the scene's contact laws at 0.1 m/s, from the scipy reference
(``engine.contact_reference``), so it says what the runs used.
"""
from __future__ import annotations

from functools import lru_cache
from typing import Mapping, Sequence

from ...engine.contact_reference import hertz_collision
from ...engine.scene import Scene
from ..spec import SCENE_AXIS, SweepSpec, scene_data
from .runs import Point

# scene -> (tag, what it reads); the order of every table and legend
READINGS: Mapping[str, tuple[str, str]] = {
    "paper_table1": ("(a)", "Table I literally"),
    "table1_wall_decade": ("(b)", "the wall a decade lower"),
    "standard": ("(c)", "both a decade lower, the standard"),
    "no_damping": ("", "no damping"),
}
STYLE: Mapping[str, dict] = {
    "paper_table1": {"color": "tab:red", "marker": "s"},
    "table1_wall_decade": {"color": "tab:blue", "marker": "^"},
    "standard": {"color": "k", "marker": "o"},
    "no_damping": {"color": "tab:green", "marker": "D"},
}
STANDARD = "standard"
AT_SPEED = 0.1  # [m/s] the approach speed the labels quote e at
OPEN_LABEL = "open marker: a run of the point stopped at its cap before four laps"


@lru_cache(maxsize=16)
def restitutions(scene: str) -> tuple[float, float]:
    """(sphere-sphere, sphere-wall) restitution at AT_SPEED of a scene's contact laws."""
    s = Scene.from_dict(scene_data(scene))
    m, d = s.particles.mass, 2.0 * s.particles.radius
    pp, pw = s.particle_contacts, s.wall_contacts
    return (hertz_collision(AT_SPEED, k_n=pp.k_n, gamma_n=pp.gamma_n, m_eff=m / 2, d=d)[0],
            hertz_collision(AT_SPEED, k_n=pw.k_n, gamma_n=pw.gamma_n, m_eff=m, d=d)[0])


def label(scene: str) -> str:
    """'(c) both a decade lower, the standard: e = 0.89, e_w = 0.65'."""
    tag, what = READINGS.get(scene, ("", scene))
    e, e_w = restitutions(scene)
    return f"{tag} {what}: e = {e:.2f}, e_w = {e_w:.2f}".strip()


def tag(scene: str) -> str:
    """'(a)', '(b)', '(c)', or the scene's name for another scene."""
    return READINGS.get(scene, (scene, ""))[0] or scene


def by_reading(points: Sequence[Point]) -> dict[str, list[Point]]:
    """The points of each scene of the ``scenes`` axis, in READINGS order (others after)."""
    out: dict[str, list[Point]] = {}
    for p in points:
        out.setdefault(p.values[SCENE_AXIS], []).append(p)
    order = list(READINGS)
    return dict(sorted(out.items(), key=lambda kv: (order.index(kv[0]) if kv[0] in order
                                                    else len(order), kv[0])))


def run_note(spec: SweepSpec, seeds: Sequence[int] | None = None) -> str:
    """What a plot's points are: seeds (``seeds``, those the runs have, else the spec's), run
    length, what is left out, the error bars."""
    seeds = seeds or spec.seeds or ()
    which = (f"{len(seeds)} seeds ({seeds[0]}-{seeds[-1]})" if len(seeds) > 1
             else f"seed {seeds[0]}" if seeds else "the scene's seed")
    n = spec.length
    length = (f"each run until the average sphere has done {n.laps:g} laps, at most "
              f"{n.max_duration:g} s" if n.laps is not None else f"{n.duration:g} s per run")
    return (f"{which} per point; {length}; the first {n.warmup:g} s left out; bars: "
            "standard error of the mean across seeds")
