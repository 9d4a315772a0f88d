# SPDX-License-Identifier: MIT
"""Sphere-sphere loop over the flat half neighbour list, writing into the preallocated force
array."""
import math

from .contact import hertz_force, minimum_image
from .integrators import evaluated_velocity
from .jit import inline_kernel


@inline_kernel
def pair_forces(pos, vel, force, pair_start, pair_i, pair_j, period, periodic, diameter, k_n,
                gamma_m, inv_d, track, since, step, events, n_events, stacked, accel, inv_dt):
    """Add the Hertz forces of all touching listed pairs to ``force`` (n, 2) [N].

    pos, vel: (n, 2) [m], [m/s] at the evaluation point of the step (with ``stacked``, vel and
    accel are a verlet stack's rows r_1, r_2 and inv_dt = 1/dt [1/s]: see
    ``integrators.evaluated_velocity``); the pairs are entries 0 to pair_start[n] - 1 of
    pair_i, pair_j (see :func:`cell_list.build_neighbours`), walked as
    one flat list (rows of varying length would cost a mispredicted loop exit per sphere);
    period [m] along y (minimum image when ``periodic``). With ``track``, ``since`` holds each
    pair's contact start step (-1: apart), and a contact that ends is written to ``events``
    (cap, 4) as (i, j, start step, end step) and counted in ``n_events[0]``.
    Returns (largest overlap [m], a particle of that contact).
    """
    n = pos.shape[0]
    d2 = diameter * diameter
    worst = 0.0
    worst_i = -1
    for p in range(pair_start[n]):
        i = pair_i[p]
        j = pair_j[p]
        dx = pos[i, 0] - pos[j, 0]
        dy = pos[i, 1] - pos[j, 1]
        if periodic:
            dy = minimum_image(dy, period)
        r2 = dx * dx + dy * dy
        touching = r2 < d2
        if touching:
            r = math.sqrt(r2)
            inv_r = 1.0 / r  # one division, not two
            nx = dx * inv_r
            ny = dy * inv_r
            overlap = diameter - r
            vx = (evaluated_velocity(stacked, vel, accel, i, 0, inv_dt)
                  - evaluated_velocity(stacked, vel, accel, j, 0, inv_dt))
            vy = (evaluated_velocity(stacked, vel, accel, i, 1, inv_dt)
                  - evaluated_velocity(stacked, vel, accel, j, 1, inv_dt))
            rate = -(vx * nx + vy * ny)
            f = hertz_force(overlap, rate, k_n, gamma_m, inv_d)
            force[i, 0] += f * nx
            force[i, 1] += f * ny
            force[j, 0] -= f * nx
            force[j, 1] -= f * ny
            if overlap > worst:
                worst = overlap
                worst_i = i
        if track and touching != (since[p] >= 0):  # a contact begins or ends: rare
            if touching:
                since[p] = step
            else:
                k = n_events[0]
                if k < events.shape[0]:
                    events[k, 0] = i
                    events[k, 1] = j
                    events[k, 2] = since[p]
                    events[k, 3] = step
                    n_events[0] = k + 1
                since[p] = -1
    return worst, worst_i
