# SPDX-License-Identifier: MIT
"""``sawtooth-twin contacts SCENE``: what a scene's contact laws do in one head-on collision.

For each contact kind of the scene (sphere-sphere with m_eff = m/2, sphere-wall with m_eff = m)
the restitution coefficient e and the contact duration at approach speeds of 0.02-1 m/s, from
the scipy reference of the clamped law (``contact_reference.hertz_collision``; the engine
matches it to 1e-4 in e at dt = 1e-5 s, tests/engine/test_collisions.py). This is the table a lab
compares with its own rig's measured e(v).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from ..engine.contact_reference import hertz_collision, undamped_hertz_duration
from ..engine.scene import ContactLaw, Scene
from .markdown import table
from .plotting import pyplot, save

SPEEDS = (0.02, 0.05, 0.1, 0.2, 0.4, 0.7, 1.0)  # [m/s] the table's approach speeds
CURVE_POINTS = 16  # speeds per curve in the PNG (log-spaced over the table's range)


@dataclass(frozen=True)
class ContactKind:
    """One contact law of a scene: ``kind`` 'sphere-sphere' or 'sphere-wall', its law,
    m_eff [kg] and the sphere diameter d [m]."""
    kind: str
    law: ContactLaw
    m_eff: float
    d: float

    def collision(self, v: float) -> tuple[float, float]:
        """(e, contact duration [s]) of a head-on collision at approach speed v [m/s]."""
        return hertz_collision(v, k_n=self.law.k_n, gamma_n=self.law.gamma_n, m_eff=self.m_eff,
                               d=self.d)

    @property
    def origin(self) -> str:
        """Where gamma_n came from, as text."""
        if self.law.restitution is None:
            return "gamma_n given"
        return (f"gamma_n solved from restitution e = {self.law.restitution:g} at "
                f"{self.law.at_speed:g} m/s")


def contact_kinds(scene: Scene) -> list[ContactKind]:
    """The scene's contact laws with their effective masses (absent blocks left out)."""
    p = scene.particles
    out = []
    if scene.particle_contacts is not None:
        out.append(ContactKind("sphere-sphere", scene.particle_contacts, p.mass / 2.0,
                               p.diameter))
    if scene.wall_contacts is not None:
        out.append(ContactKind("sphere-wall", scene.wall_contacts, p.mass, p.diameter))
    return out


def table_lines(kinds: Sequence[ContactKind], speeds: Sequence[float] = SPEEDS) -> list[str]:
    """The markdown tables: per kind its constants, then e and the duration at each speed."""
    lines = []
    for c in kinds:
        rows = []
        for v in speeds:
            e, t_c = c.collision(v)
            t_0 = undamped_hertz_duration(v, k_n=c.law.k_n, m_eff=c.m_eff, d=c.d)
            rows.append((f"{v:g}", f"{e:.4f}", f"{1e3 * t_c:.3f}", f"{1e3 * t_0:.3f}"))
        lines += [f"{c.kind}: k_n = {c.law.k_n:.6g} N/m, gamma_n = {c.law.gamma_n:.6g} 1/s "
                  f"({c.origin}), m_eff = {c.m_eff:.4g} kg, d = {c.d:.4g} m", "",
                  *table(("v [m/s]", "e", "contact duration [ms]",
                          "undamped Hertz duration [ms]"), rows), ""]
    return lines


def plot(kinds: Sequence[ContactKind], path: Path, *, title: str,
         speeds: Sequence[float] = SPEEDS) -> Path:
    """e(v) and the contact duration against v for every kind, on log speed axes."""
    plt = pyplot()
    vs = np.geomspace(min(speeds), max(speeds), CURVE_POINTS)
    fig, (ax_e, ax_t) = plt.subplots(1, 2, figsize=(11, 4.4))
    for c in kinds:
        e, t_c = np.array([c.collision(float(v)) for v in vs]).T
        label = f"{c.kind}: k_n = {c.law.k_n:.3g} N/m, gamma_n = {c.law.gamma_n:.4g} 1/s"
        (line,) = ax_e.plot(vs, e, "o-", ms=3, label=label)
        ax_t.plot(vs, 1e3 * t_c, "o-", ms=3, color=line.get_color(), label=label)
        ax_t.plot(vs, [1e3 * undamped_hertz_duration(float(v), k_n=c.law.k_n, m_eff=c.m_eff,
                                                     d=c.d) for v in vs],
                  ":", color=line.get_color(), label=f"{c.kind}: undamped Hertz")
        if c.law.restitution is not None:
            ax_e.plot([c.law.at_speed], [c.law.restitution], "k*", ms=11, zorder=5)
            ax_e.annotate(f"given: e = {c.law.restitution:g} at {c.law.at_speed:g} m/s",
                          (c.law.at_speed, c.law.restitution), textcoords="offset points",
                          xytext=(6, 6), fontsize=8)
    ax_e.set(xscale="log", xlabel="approach speed v [m/s]", ylabel="restitution e", ylim=(0, 1),
             title="restitution of a head-on collision")
    ax_t.set(xscale="log", xlabel="approach speed v [m/s]", ylabel="contact duration [ms]",
             title="contact duration")
    for ax in (ax_e, ax_t):
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    return save(fig, path)
