# SPDX-License-Identifier: MIT
"""Independent references, written apart from the engine: scipy ODE solutions and closed forms.

The single-collision references live in ``sawtooth_twin/engine/contact_reference.py`` (the accuracy
study uses them too) and are re-exported here; that module imports nothing of the engine, and
neither does the rest of this file.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from sawtooth_twin.engine.contact_reference import (  # noqa: F401
    ATOL,
    RTOL,
    hertz_collision,
    undamped_hertz_duration,
)


def ramirez_restitution_first_order(v: float, *, k_n: float, gamma_n: float, m_eff: float,
                                    d: float) -> tuple[float, float]:
    """First order of Ramirez et al. (PRE 60, 4465, 1999): e = 1 - C1 x, with
    x = gamma_n / gamma_scale (``docs/scenes.md``, contacts given by restitution). Returns
    (e, x)."""
    x = (gamma_n * m_eff / k_n) * (k_n / (m_eff * math.sqrt(d))) ** 0.4 * v ** 0.2
    return 1.0 - 1.15344 * x, x


def kondic_sphere(t_end: float, *, v0: np.ndarray, w0: np.ndarray, radius: float,
                  mass: float, mu_s: float, mu_d: float, g: float, amplitude: float,
                  frequency: float, t_eval: np.ndarray) -> dict[str, np.ndarray]:
    """One sphere on the plate in the container frame, by event-located piecewise integration
    (starting at x = 0): rolling segments use the constraint force f = -(2/7) F_o while
    |f| <= mu_s m g; sliding segments f = -mu_d m g s/|s| until the slip s passes through zero.
    F_o = (-m A omega^2 cos(omega t), 0). Returns t, x, v, w at t_eval (t_eval > 0 sorted)."""
    omega = 2 * math.pi * frequency
    inertia = 0.4 * mass * radius ** 2
    direction = np.zeros(2)

    def drive(t):
        return np.array([-mass * amplitude * omega ** 2 * math.cos(omega * t), 0.0])

    def slip(y):
        return np.array([y[2] - radius * y[5], y[3] + radius * y[4]])

    def rhs(t, y, rolling):
        fo = drive(t)
        if rolling:
            f = -2.0 / 7.0 * fo
        else:
            s = slip(y)
            norm = np.linalg.norm(s)
            f = -mu_d * mass * g * (s / norm if norm > 1e-14 else direction)
        a = (fo + f) / mass
        return [y[2], y[3], a[0], a[1], radius * f[1] / inertia, -radius * f[0] / inertia]

    def roll_fails(t, y, rolling):
        return mu_s * mass * g - np.linalg.norm(2.0 / 7.0 * drive(t))

    def slip_stops(t, y, rolling):
        return slip(y) @ direction

    for ev in (roll_fails, slip_stops):
        ev.terminal = True
        ev.direction = -1

    y = np.concatenate([np.zeros(2), v0, w0]).astype(float)
    rolling = bool(np.linalg.norm(slip(y)) < 1e-12)
    if not rolling:
        direction = slip(y) / np.linalg.norm(slip(y))
    t = 0.0
    ts, ys = [], []
    while t_eval.size:
        if rolling and roll_fails(t, y, True) < 0:
            rolling = False
            direction = drive(t) / np.linalg.norm(drive(t))
        sol = solve_ivp(rhs, (t, t_end), y, method="DOP853", rtol=RTOL, atol=1e-14,
                        events=roll_fails if rolling else slip_stops, args=(rolling,),
                        dense_output=True)
        stopped = sol.t_events[0].size > 0
        t_stop = sol.t_events[0][0] if stopped else t_end
        sel = t_eval[t_eval <= t_stop]
        if sel.size:
            ts.append(sel)
            ys.append(sol.sol(sel).T)
        t_eval = t_eval[t_eval > t_stop]
        y = sol.sol(t_stop)
        t = t_stop
        if not stopped:
            break
        if rolling:
            rolling = False
            direction = drive(t) / np.linalg.norm(drive(t))
        else:
            rolling = True
            s = slip(y)  # ~0 at the event; remove the rest (2/7 translation, 5/7 spin)
            y[2:4] -= 2.0 / 7.0 * s
            y[4] -= 5.0 / 7.0 * s[1] / radius
            y[5] += 5.0 / 7.0 * s[0] / radius
    Y = np.concatenate(ys)
    return {"t": np.concatenate(ts), "x": Y[:, :2], "v": Y[:, 2:4], "w": Y[:, 4:6]}


def slip_to_rolling(*, v0: np.ndarray, mu_d: float, g: float, amplitude: float,
                    frequency: float) -> tuple[float, np.ndarray]:
    """A sphere without spin sliding at v0 [m/s] on the plate: the time [s] at which its slip s
    (= v - R w x z, starting at v0) has decayed to zero, and its velocity [m/s] then. The slip
    may curve (the drive F_o = (-m A omega^2 cos(omega t), 0) pulls it sideways); friction
    -mu_d m g s/|s| decelerates the translation by mu_d g and the slip by (7/2) mu_d g.
    DOP853 with an event at |s| = 1e-9 m/s."""
    omega = 2 * math.pi * frequency

    def rhs(t, y):  # y = (vx, vy, sx, sy)
        fo = np.array([-amplitude * omega ** 2 * math.cos(omega * t), 0.0])
        u = y[2:] / np.linalg.norm(y[2:])
        return np.concatenate([fo - mu_d * g * u, fo - 3.5 * mu_d * g * u])

    def stops(t, y):
        return np.linalg.norm(y[2:]) - 1e-9

    stops.terminal = True
    v0 = np.asarray(v0, dtype=float)
    sol = solve_ivp(rhs, (0.0, 1.0), np.concatenate([v0, v0]), method="DOP853", rtol=RTOL,
                    atol=1e-15, events=stops)
    y = sol.y_events[0][0]
    return float(sol.t_events[0][0]), y[:2] - 2.0 / 7.0 * y[2:]
