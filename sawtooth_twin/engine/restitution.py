# SPDX-License-Identifier: MIT
"""Contacts given by restitution: the damping gamma_n [1/s] at which the clamped contact law
gives a head-on collision at a given approach speed a given restitution coefficient e.

The law is the engine's, F = sqrt(delta/d) (k_n delta + gamma_n m_eff delta_dot) clamped at 0
(m_eff = m/2 between spheres, m against a wall), solved by the independent scipy reference
(:func:`contact_reference.hertz_collision`) and inverted with Brent's method.

Scaling: in units of the maximal compression and its time, the law has one parameter,
x = gamma_n / gamma_scale with gamma_scale = (k_n / m_eff) (m_eff sqrt(d) / k_n)^(2/5) v^(-1/5)
(Ramirez et al.'s damping parameter, PRE 60, 4465), so e = E(x) for every k_n, m_eff, d and v
(checked to 1e-11 by tests/engine/test_restitution.py). E falls strictly from 1 at x = 0
(1 - 1.1534 x for small x) to 0 as x -> infinity, like 1.3104 x^(-5/3): the clamp does not keep
e above 0, it makes the spheres part slowly (the contact lasts ~ gamma_n m_eff / k_n). So the
law reaches every e in (0, 1]. The solve is done once per e (on E, in x) and cached; the
solver accepts ``E_MIN <= e <= E_MAX`` and e = 1 (gamma_n = 0).
"""
from __future__ import annotations

import math
from functools import lru_cache

from scipy.optimize import brentq

from .contact_reference import hertz_collision

E_MIN = 1e-6       # E(1e6) = 1.3e-10 and E(1e-7) = 1 - 1.15e-7: both inside X_BRACKET
E_MAX = 1 - 1e-6
X_BRACKET = (1e-7, 1e6)
SMALL_X_SLOPE = 1.154      # E(x) > 1 - SMALL_X_SLOPE x (Ramirez et al.'s first order: 1.1534)
LARGE_X_COEFF = 1.311      # E(x) < LARGE_X_COEFF x^(-5/3) (the asymptote: 1.3104 x^(-5/3))
REACHABLE = (f"the clamped contact law gives 0 < e <= 1 at any approach speed (e = 1 at "
             f"gamma_n = 0; e -> 0 only as gamma_n -> infinity, like gamma_n^(-5/3)); allowed: "
             f"{E_MIN:g} <= e <= 1 - {1 - E_MAX:.0e}, or e = 1")


class UnreachableRestitution(ValueError):
    """An e the clamped law cannot give (or the solver does not resolve); the message names
    the allowed range."""


def damping_scale(*, at_speed: float, k_n: float, m_eff: float, d: float) -> float:
    """gamma_scale [1/s]: the gamma_n of x = 1 at approach speed ``at_speed`` [m/s]
    (k_n [N/m], m_eff [kg], d [m])."""
    return (k_n / m_eff) * (m_eff * math.sqrt(d) / k_n) ** 0.4 * at_speed ** -0.2


def restitution_of(x: float) -> float:
    """E(x): the restitution of the clamped law at dimensionless damping x >= 0 (the reference
    at k_n = m_eff = d = v = 1, where gamma_n = x)."""
    return hertz_collision(1.0, k_n=1.0, gamma_n=x, m_eff=1.0, d=1.0)[0]


@lru_cache(maxsize=256)
def dimensionless_damping(e: float) -> float:
    """x with E(x) = e, to a relative 1e-12; 0 for e = 1. Raises UnreachableRestitution for
    an e outside [E_MIN, E_MAX] other than 1."""
    if isinstance(e, bool) or not isinstance(e, (int, float)) or not math.isfinite(e) \
            or not (E_MIN <= e <= E_MAX or e == 1.0):
        raise UnreachableRestitution(f"e = {e!r} is outside the allowed range: {REACHABLE}")
    if e == 1.0:
        return 0.0  # the undamped law conserves the normal energy exactly
    seen: dict[float, float] = {}

    def excess(log_x: float) -> float:  # memoised: brentq re-evaluates the bracket ends
        if log_x not in seen:
            seen[log_x] = restitution_of(math.exp(log_x)) - e
        return seen[log_x]

    # the two bounds of E bracket the root; the wide bracket is the fallback
    lo = math.log(max((1.0 - e) / SMALL_X_SLOPE, X_BRACKET[0]))
    hi = math.log(min((e / LARGE_X_COEFF) ** -0.6, X_BRACKET[1]))
    if not (lo < hi and excess(lo) > 0.0 > excess(hi)):
        lo, hi = (math.log(x) for x in X_BRACKET)
    return math.exp(brentq(excess, lo, hi, xtol=1e-12, rtol=1e-15, maxiter=200))


def damping_for_restitution(e: float, *, at_speed: float, k_n: float, m_eff: float,
                            d: float) -> float:
    """gamma_n [1/s] >= 0 at which a head-on collision at ``at_speed`` [m/s] has restitution
    ``e`` (k_n [N/m], m_eff [kg], d [m]). Raises UnreachableRestitution (see
    :func:`dimensionless_damping`)."""
    if not (math.isfinite(at_speed) and at_speed > 0):
        raise ValueError(f"at_speed = {at_speed!r}; allowed: a finite speed > 0 m/s")
    return dimensionless_damping(e) * damping_scale(at_speed=at_speed, k_n=k_n, m_eff=m_eff,
                                                    d=d)
