"""Sphere-sphere loop over the half neighbour list, writing into the preallocated force array."""
import math

from ..jit import inline_kernel
from .contact import hertz_force, minimum_image


@inline_kernel
def pair_forces(pos, vel, force, nbr, nbr_count, period, periodic, diameter, k_n, gamma_m, inv_d,
                track, start_step, step, events, n_events):
    """Add the Hertz forces of all touching listed pairs to ``force`` (n, 2) [N].

    pos, vel: (n, 2) [m], [m/s] at the evaluation point of the step; period [m] along y
    (minimum image when ``periodic``). With ``track``, a contact that ends is written to
    ``events`` (cap, 4) as (i, j, start step, end step) and counted in ``n_events[0]``.
    Returns (largest overlap [m], a particle of that contact).
    """
    n = pos.shape[0]
    d2 = diameter * diameter
    worst = 0.0
    worst_i = -1
    for i in range(n):
        xi = pos[i, 0]
        yi = pos[i, 1]
        vxi = vel[i, 0]
        vyi = vel[i, 1]
        fxi = 0.0
        fyi = 0.0
        for q in range(nbr_count[i]):
            j = nbr[i, q]
            dx = xi - pos[j, 0]
            dy = yi - pos[j, 1]
            if periodic:
                dy = minimum_image(dy, period)
            r2 = dx * dx + dy * dy
            if r2 < d2:
                r = math.sqrt(r2)
                inv_r = 1.0 / r  # one division, not two
                nx = dx * inv_r
                ny = dy * inv_r
                overlap = diameter - r
                rate = -((vxi - vel[j, 0]) * nx + (vyi - vel[j, 1]) * ny)
                f = hertz_force(overlap, rate, k_n, gamma_m, inv_d)
                fxi += f * nx
                fyi += f * ny
                force[j, 0] -= f * nx
                force[j, 1] -= f * ny
                if overlap > worst:
                    worst = overlap
                    worst_i = i
                if track and start_step[i, q] < 0:
                    start_step[i, q] = step
            elif track and start_step[i, q] >= 0:
                k = n_events[0]
                if k < events.shape[0]:
                    events[k, 0] = i
                    events[k, 1] = j
                    events[k, 2] = start_step[i, q]
                    events[k, 3] = step
                    n_events[0] = k + 1
                start_step[i, q] = -1
        force[i, 0] += fxi
        force[i, 1] += fyi
    return worst, worst_i
