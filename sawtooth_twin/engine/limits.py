# SPDX-License-Identifier: MIT
"""Time-step and contact-resolution limits, checked before a run, and the run-time guard bounds.

A head-on Hertz collision at the scene's reference speed v_ref reaches the overlap
delta_max = (5 m_eff v_ref^2 / (4 rho))^(2/5) with rho = k_n / sqrt(d); there the contact's
stiffness is 1.5 rho sqrt(delta_max), its angular frequency omega = sqrt(1.5 rho sqrt(delta_max)
/ m_eff), and its damping rate gamma_n sqrt(delta_max / d). A scene is refused when omega dt or the
damping rate times dt exceed half the integrator's stability limit (gear5 with one corrector
pass: omega dt < 0.8, rate dt < 0.16; velocity Verlet: omega dt < 2; the table in
``integrators.py``), or when delta_max exceeds
MAX_OVERLAP_FRACTION of d (contacts too soft for the drive: the model stops meaning anything).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import SimulationUnstable
from .integrators import INTEGRATORS
from .scene import Scene

MAX_OVERLAP_FRACTION = 0.25
RUNAWAY_SPEED_FACTOR = 10.0
_SAFETY = 0.5


@dataclass(frozen=True)
class ContactScale:
    """How one contact kind behaves at v_ref: omega [rad/s], damping rate [1/s],
    duration t_c [s] of the undamped collision, overlap fraction delta_max / d, max_dt [s]."""
    kind: str
    omega: float
    rate: float
    duration: float
    overlap_fraction: float
    max_dt: float


def reference_speed(scene: Scene) -> float:
    """Largest relative impact speed the scene is expected to produce [m/s]."""
    v = 0.1
    if scene.drive is not None:
        v += 2.0 * scene.drive.amplitude * 2.0 * math.pi * scene.drive.frequency
    v += 2.0 * scene.particles.initial_speed
    if scene.particles.velocities is not None:
        vel = scene.particles.velocities
        v += 2.0 * float(max(math.hypot(*row) for row in vel))
    if scene.particles.spins is not None and scene.base is not None:
        # base friction turns a spin w into rolling at up to (2/7) R w
        w = float(max(math.hypot(*row) for row in scene.particles.spins))
        v += 2.0 * (2.0 / 7.0) * scene.particles.radius * w
    return v


def contact_scales(scene: Scene) -> list[ContactScale]:
    """Every contact law of ``scene`` at its reference impact speed: the scales the time-step check
    compares dt with."""
    p = scene.particles
    v = reference_speed(scene)
    laws = []
    if scene.particle_contacts is not None and p.count > 1:
        laws.append(("sphere-sphere", scene.particle_contacts, p.mass / 2.0))
    if scene.wall_contacts is not None:
        laws.append(("sphere-wall", scene.wall_contacts, p.mass))
    integ = INTEGRATORS[scene.integrator.method]
    omega_lim, rate_lim = integ.omega_dt_limit, integ.rate_dt_limit
    out = []
    for kind, law, m_eff in laws:
        rho = law.k_n / math.sqrt(p.diameter)
        delta = (5.0 * m_eff * v * v / (4.0 * rho)) ** 0.4
        omega = math.sqrt(1.5 * rho * math.sqrt(delta) / m_eff)
        rate = law.gamma_n * math.sqrt(delta / p.diameter)
        max_dt = _SAFETY * min(omega_lim / omega, rate_lim / rate if rate > 0 else math.inf)
        duration = 2.9433 * (5.0 * m_eff / (4.0 * rho)) ** 0.4 * v ** -0.2
        out.append(ContactScale(kind, omega, rate, duration, delta / p.diameter, max_dt))
    return out


def max_stable_dt(scene: Scene) -> float:
    """The largest dt [s] that resolves every contact of the scene (inf without contacts)."""
    return min((c.max_dt for c in contact_scales(scene)), default=math.inf)


def check_scene(scene: Scene) -> None:
    """Raise SimulationUnstable when the scene's dt cannot resolve its stiffest contact."""
    dt = scene.integrator.dt
    v = reference_speed(scene)
    for c in contact_scales(scene):
        if c.overlap_fraction > MAX_OVERLAP_FRACTION:
            raise SimulationUnstable(
                f"{c.kind} contacts are too soft for impacts at {v:.3g} m/s: they would overlap "
                f"by {100 * c.overlap_fraction:.0f} % of the diameter (allowed: "
                f"{100 * MAX_OVERLAP_FRACTION:.0f} %); raise k_n or lower the drive")
        if dt > c.max_dt:
            raise SimulationUnstable(
                f"integrator.dt = {dt:.3g} s cannot resolve the {c.kind} contact "
                f"(omega dt = {c.omega * dt:.3g}, damping rate dt = {c.rate * dt:.3g}, contact "
                f"lasts {c.duration:.3g} s at {v:.3g} m/s) with {scene.integrator.method}; "
                f"the largest dt that would work is {max_stable_dt(scene):.3g} s",
                max_dt=max_stable_dt(scene))


def runaway_speed(scene: Scene) -> float:
    """A sphere faster than this [m/s] means the integration has run away."""
    return RUNAWAY_SPEED_FACTOR * reference_speed(scene)
