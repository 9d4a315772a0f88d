# SPDX-License-Identifier: MIT
"""The contact law: pure functions of one contact (and the periodic minimum image).

F_n = sqrt(delta / d) (k_n delta + gamma_n m_eff delta_dot), clamped at 0 (never attractive),
where delta = overlap [m] and delta_dot = d(delta)/dt [m/s] is positive while the spheres
approach. The damping term therefore opposes the relative normal motion (the paper's vector
form -gamma m_eff v_n with v_n the normal relative velocity).
"""
import math

from .jit import inline_kernel, kernel


@inline_kernel
def hertz_force(overlap: float, overlap_rate: float, k_n: float, gamma_m: float,
                inv_d: float) -> float:
    """Normal force [N] >= 0 for overlap [m] > 0, overlap_rate [m/s], k_n [N/m],
    gamma_m = gamma_n * m_eff [kg/s], inv_d = 1/d [1/m]."""
    f = math.sqrt(overlap * inv_d) * (k_n * overlap + gamma_m * overlap_rate)
    return f if f > 0.0 else 0.0


@kernel
def hertz_energy(overlap: float, k_n: float, inv_d: float) -> float:
    """Elastic energy [J] of a contact: U = (2/5) k_n sqrt(1/d) overlap^(5/2), dU/d(overlap) = F."""
    if overlap <= 0.0:
        return 0.0
    return 0.4 * k_n * math.sqrt(inv_d) * overlap * overlap * math.sqrt(overlap)


@inline_kernel
def minimum_image(dy: float, period: float) -> float:
    """The periodic image of a y separation dy [m] nearest to zero (period [m] along y)."""
    if dy > 0.5 * period:
        return dy - period
    if dy < -0.5 * period:
        return dy + period
    return dy
