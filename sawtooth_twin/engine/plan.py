# SPDX-License-Identifier: MIT
"""Scene -> Plan: which terms exist. The kernel factory builds from the Plan, nothing else."""
from __future__ import annotations

from dataclasses import dataclass

from .scene import Scene

# Fewest spheres for a settle plan: below, the data stays in the L1 cache and the one pass gains
# little or loses (bench/settle.py, separate / one pass at 126 / 500 / 2,000 / 10,000 spheres:
# Intel Xeon, sphere-wise pass, gear5 0.94 / 1.21 / 1.35 / 1.38x, verlet 1.16 / 1.26 / 1.33 /
# 1.25x; AMD EPYC, column-wise pass, gear5 1.03 / 1.15 / 1.14 / 1.13x, verlet 1.05 / 1.16 /
# 1.16 / 1.15x).
SETTLE_MIN_SPHERES = 256


@dataclass(frozen=True)
class Plan:
    """The compile-time shape of a scene: absent terms are absent code in the kernel.

    method: integrator name; pairs: sphere-sphere contacts; walls: side walls; base: Kondic
    friction with spin; drive: inertial shaking force; periodic: the corridor wraps along y;
    observe: record contact events (contact durations, post-collision angles); flush: run
    with subnormal numbers flushed to zero (``kernels/fpenv.py``; off only to measure what
    that saves); resort: re-sort the spheres in space at a neighbour-list rebuild
    (``engine/ordering.py``; off to measure what that saves, and without pairs it does nothing);
    settle: keep the stacks corrected between steps and settle a step and predict the next in
    one pass (``kernels/step.settle_spheres``): scenes without base friction only, on by
    default from SETTLE_MIN_SPHERES spheres (off to compare with the separate passes);
    profile: count the cycles of each stage of the running kernel (``kernels/cycles.py``,
    ``Simulator.stage_cycles``; off by default: a profile kernel reads the counter about a
    dozen times a step).
    """
    method: str
    pairs: bool
    walls: bool
    base: bool
    drive: bool
    periodic: bool
    observe: bool
    flush: bool = True
    resort: bool = True
    settle: bool = False
    profile: bool = False

    BLOCKS = ("pairs", "walls", "base", "drive", "periodic")

    @classmethod
    def of(cls, scene: Scene, *, observe: bool = True, flush: bool = True,
           resort: bool = True) -> "Plan":
        """The plan of ``scene``: every block it has, recording events with ``observe``."""
        return cls(method=scene.integrator.method,
                   pairs=scene.particle_contacts is not None and scene.particles.count > 1,
                   walls=scene.channel is not None,
                   base=scene.base is not None,
                   drive=scene.drive is not None,
                   periodic=scene.channel is not None,
                   observe=observe, flush=flush, resort=resort,
                   settle=(scene.base is None
                           and scene.particles.count >= SETTLE_MIN_SPHERES))

    def __post_init__(self) -> None:
        if self.settle and self.base:
            raise ValueError("settle is for scenes without base friction: the base's spins "
                             "need the predicted stack in place")

    @property
    def stacked_velocities(self) -> bool:
        """True for verlet's settle plans, which write no velocity array: their contact loops
        read the velocities from the corrected stack (``integrators.evaluated_velocity``)."""
        return self.settle and self.method == "verlet"

    def variant(self, other: "Plan") -> "Plan":
        """``other``, checked to be this plan with blocks left out (a kernel variant: the same
        scene run without a term); observe, flush, resort, settle and profile are free.
        ValueError if it adds a block or names another integrator (whose stacks have another
        depth)."""
        if other.method != self.method:
            raise ValueError(f"the plan's method {other.method!r} is not the scene's "
                             f"integrator {self.method!r}")
        added = [b for b in self.BLOCKS if getattr(other, b) and not getattr(self, b)]
        if added:
            raise ValueError(f"the plan adds {', '.join(added)}, which the scene lacks; a "
                             "variant may only leave blocks out")
        return other
