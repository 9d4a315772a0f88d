# SPDX-License-Identifier: MIT
"""High-accuracy references for single collisions, written apart from the engine.

Nothing here imports the engine: the head-on collision is a scipy ODE solution (DOP853 at
rtol 1e-12) of the contact law as ``docs/model.md`` states it, and the undamped duration is
Hertz's closed form. The accuracy study (``studies/accuracy/``), the scene loader (contacts
given by restitution, ``restitution.py``) and the tests (``tests/reference.py`` re-exports
these) use them.
"""
from __future__ import annotations

import math

from scipy.integrate import solve_ivp

RTOL = 1e-12
ATOL = 1e-15


def hertz_collision(v: float, *, k_n: float, gamma_n: float, m_eff: float, d: float,
                    clamp: bool = True) -> tuple[float, float]:
    """Head-on collision at approach speed v [m/s] of the force law
    F = sqrt(delta/d) (k_n delta + gamma_n m_eff delta'), clamped at 0 when ``clamp``
    (k_n [N/m], gamma_n [1/s], m_eff [kg], d [m]).
    Integrates m_eff delta'' = -F with DOP853 until the spheres separate.
    Returns (restitution coefficient, contact duration [s]).

    With the clamp, once the force reaches zero while the spheres recede (k_n delta +
    gamma_n m_eff delta' = 0 with delta' < 0) it stays zero: delta' is then constant, so
    k_n delta + gamma_n m_eff delta' only falls further. The spheres fly apart freely from
    there; the separation is taken in closed form (at any damping, however slowly they part).
    """

    def force(delta: float, rate: float) -> float:
        f = math.sqrt(max(delta, 0.0) / d) * (k_n * delta + gamma_n * m_eff * rate)
        return max(f, 0.0) if clamp else f

    def rhs(t, y):
        return [y[1], -force(y[0], y[1]) / m_eff]

    def separated(t, y):
        return y[0]
    separated.terminal = True
    separated.direction = -1

    def force_off(t, y):  # positive while approaching; crosses zero only while receding
        return k_n * y[0] + gamma_n * m_eff * y[1]
    force_off.terminal = True
    force_off.direction = -1

    t_scale = 2.9433 * (5.0 * m_eff * math.sqrt(d) / (4.0 * k_n)) ** 0.4 * v ** -0.2
    # start a hair inside the contact so that the event at delta = 0 is the end
    t0 = 1e-9 * t_scale
    events = (separated, force_off) if clamp else (separated,)
    sol = solve_ivp(rhs, (0.0, 20 * t_scale), [v * t0, v], method="DOP853", rtol=RTOL,
                    atol=ATOL * v, events=events, dense_output=False)
    if clamp and sol.t_events[1].size:
        delta_c, rate_c = sol.y_events[1][0]
        return -rate_c / v, sol.t_events[1][0] + t0 + delta_c / -rate_c
    if not sol.t_events[0].size:
        raise RuntimeError("no separation found")
    t_end = sol.t_events[0][0] + t0
    v_end = sol.y_events[0][0][1]
    return -v_end / v, t_end


def undamped_hertz_duration(v: float, *, k_n: float, m_eff: float, d: float) -> float:
    """t_c = 2.9433 (5 m_eff / (4 rho))^(2/5) v^(-1/5) [s], rho = k_n / sqrt(d) (Hertz)."""
    rho = k_n / math.sqrt(d)
    return 2.9433 * (5.0 * m_eff / (4.0 * rho)) ** 0.4 * v ** -0.2
