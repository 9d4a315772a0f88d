# SPDX-License-Identifier: MIT
"""The integrators, one table: every fact about an integrator that Python code needs.

An entry gives the name a scene's ``integrator.method`` takes, the depth of its stack of scaled
derivatives r_k = dt^k / k! d^k x / dt^k, where it goes unstable (``limits.py`` refuses a dt at
half of that), and how large a damping rate it follows (the base friction's slip hold). Its
code is the predictor and corrector in ``kernels/integrators.py``, chosen by the Plan's
``method`` (the step kernel's ``GEAR`` flag). Adding an integrator is one entry here plus those
two kernels.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class IntegratorKind:
    """One integrator of the engine.

    stack_depth: K, the levels of the derivative stacks (K = 3 holds x, dt v, dt^2 a / 2).
    omega_dt_limit, rate_dt_limit: omega dt of an undamped contact and damping rate dt at
    which it goes unstable (one corrector pass for gear5); the scene check keeps both below
    half of these. damping_stable_h: the largest h = lambda dt at which it is stable on a
    damping force a = -lambda v evaluated at its predicted velocity (spectral radius of its
    one-step map; gear5 goes unstable through the eigenvalue -1, a period-2 oscillation),
    used by ``kernels.base.kondic_friction``'s slip hold.
    """

    name: str
    stack_depth: int
    omega_dt_limit: float
    rate_dt_limit: float
    damping_stable_h: float
    description: str


INTEGRATORS: dict[str, IntegratorKind] = {
    "gear5": IntegratorKind("gear5", 6, 0.8, 0.16, 0.1633,
                        "Gear's 5th-order predictor-corrector for second-order equations, one "
                        "corrector pass, coefficients for velocity-dependent forces (the "
                        "paper's)"),
    "verlet": IntegratorKind("verlet", 3, 2.0, 2.0, 1.0,
                         "velocity Verlet; velocity-dependent forces see v(t) + dt a(t)"),
}
METHODS = tuple(INTEGRATORS)  # the names, in the table's order
