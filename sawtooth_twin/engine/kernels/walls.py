# SPDX-License-Identifier: MIT
"""Sphere-wall loop over a flat list of (sphere, wall segment or vertex) items, looked up by side
and y bin. The walls argument is a ``layout.WallArrays``."""
import math

from .contact import hertz_force
from .integrators import evaluated_velocity
from .jit import inline_kernel


@inline_kernel
def build_wall_items(pos, walls, inv_bin, reach, start, wall_i, wall_item):
    """The wall segments (item s) and vertices (item -1 - v) within ``reach`` [m] of each
    sphere's centre, from its slot's lists, written sphere by sphere into a flat list: entries
    start[i] to start[i + 1] - 1 of wall_i (cap,) int64 (= i) and wall_item (cap,) int64 belong
    to sphere i; start (n + 1,) int64. Returns False if more than cap items were found (the
    list is then empty)."""
    n = pos.shape[0]
    cap = wall_i.shape[0]
    nbins = walls.x_near.shape[0] // 2
    reach2 = reach * reach
    c = 0
    for i in range(n):
        start[i] = c
        px = pos[i, 0]
        py = pos[i, 1]
        b = min(max(int(py * inv_bin), 0), nbins - 1)
        if px < 0.0:
            b += nbins
        if abs(px) + reach > walls.x_near[b]:
            for q in range(walls.seg_start[b], walls.seg_start[b + 1]):
                s = walls.seg_items[q]
                rx = px - walls.seg_a[s, 0]
                ry = py - walls.seg_a[s, 1]
                t = min(max(rx * walls.seg_e[s, 0] + ry * walls.seg_e[s, 1], 0.0),
                        walls.seg_len[s])
                dx = rx - t * walls.seg_e[s, 0]
                dy = ry - t * walls.seg_e[s, 1]
                if dx * dx + dy * dy < reach2:
                    if c < cap:
                        wall_i[c] = i
                        wall_item[c] = s
                    c += 1
            for q in range(walls.vert_start[b], walls.vert_start[b + 1]):
                v = walls.vert_items[q]
                dx = px - walls.vert_p[v, 0]
                dy = py - walls.vert_p[v, 1]
                if dx * dx + dy * dy < reach2:
                    if c < cap:
                        wall_i[c] = i
                        wall_item[c] = -1 - v
                    c += 1
    if c > cap:
        start[n] = 0
        return False
    start[n] = c
    return True


@inline_kernel
def wall_item_forces(pos, vel, force, walls, start, wall_i, wall_item, radius, k_n, gamma_m,
                     inv_d, track, touched, wall_since, wall_last, step, events, n_events,
                     stacked, accel, inv_dt):
    """Add the wall forces to ``force`` (n, 2) [N], walking the flat wall list
    (:func:`build_wall_items`: entries 0 to start[n] - 1) as one loop.

    A sphere feels a segment where its centre projects inside it, and a vertex only where it
    projects outside both segments meeting there, so a corner is never felt twice. With
    ``track``, ``touched`` (n,) bool is all False on entry (and left so), ``wall_since`` (n,)
    holds the step at which each sphere's wall contact began (-1: none), ``wall_last`` (n, 4)
    the items of its latest step in wall contact (largest overlap [m], its item, the
    second-largest overlap [m] or 0, its item or the first item again), and the end of a
    contact is written to ``events`` (cap, 7) as (i, first step in contact, first step apart,
    vx, vy, item of the largest overlap in the last step in contact, item of the second-largest
    one, equal to the former when only one item overlapped); items as in
    :func:`build_wall_items`. vel, accel, inv_dt, stacked: the velocities at the evaluation
    point (``integrators.evaluated_velocity``). Returns (largest overlap [m], its particle).
    """
    n = pos.shape[0]
    r2 = radius * radius
    worst = 0.0
    worst_i = -1
    for p in range(start[n]):
        i = wall_i[p]
        s = wall_item[p]
        px = pos[i, 0]
        py = pos[i, 1]
        if s >= 0:
            rx = px - walls.seg_a[s, 0]
            ry = py - walls.seg_a[s, 1]
            h = rx * walls.seg_n[s, 0] + ry * walls.seg_n[s, 1]
            if h >= radius or h <= -radius:
                continue
            t = rx * walls.seg_e[s, 0] + ry * walls.seg_e[s, 1]
            if t <= 0.0 or t >= walls.seg_len[s]:
                continue
            dist = abs(h)
            sign = 1.0 if h > 0.0 else -1.0
            nx = sign * walls.seg_n[s, 0]
            ny = sign * walls.seg_n[s, 1]
        else:
            v = -1 - s
            rx = px - walls.vert_p[v, 0]
            ry = py - walls.vert_p[v, 1]
            d2 = rx * rx + ry * ry
            if d2 >= r2 or d2 == 0.0:
                continue
            if (rx * walls.vert_e1[v, 0] + ry * walls.vert_e1[v, 1] > 0.0 or
                    rx * walls.vert_e2[v, 0] + ry * walls.vert_e2[v, 1] > 0.0):
                continue
            dist = math.sqrt(d2)
            inv_dist = 1.0 / dist
            nx = rx * inv_dist
            ny = ry * inv_dist
        overlap = radius - dist
        vx = evaluated_velocity(stacked, vel, accel, i, 0, inv_dt)
        vy = evaluated_velocity(stacked, vel, accel, i, 1, inv_dt)
        f = hertz_force(overlap, -(vx * nx + vy * ny), k_n, gamma_m, inv_d)
        force[i, 0] += f * nx
        force[i, 1] += f * ny
        if track:
            # the deepest two items of this step (the face a contact ends on: geometry.py)
            if not touched[i]:
                wall_last[i, 0] = overlap
                wall_last[i, 1] = s
                wall_last[i, 2] = 0.0
                wall_last[i, 3] = s
                touched[i] = True
            elif overlap > wall_last[i, 0]:
                wall_last[i, 2] = wall_last[i, 0]
                wall_last[i, 3] = wall_last[i, 1]
                wall_last[i, 0] = overlap
                wall_last[i, 1] = s
            elif overlap > wall_last[i, 2]:
                wall_last[i, 2] = overlap
                wall_last[i, 3] = s
        if overlap > worst:
            worst = overlap
            worst_i = i
    if track:
        # Few steps begin or end a contact: count them in a loop that vectorises, and walk
        # the spheres for the events only in a step that has some.
        changes = 0
        for i in range(n):
            changes += touched[i] != (wall_since[i] >= 0)
        if changes:
            for i in range(n):
                if touched[i] != (wall_since[i] >= 0):
                    if touched[i]:
                        wall_since[i] = step
                    else:
                        k = n_events[0]
                        if k < events.shape[0]:
                            events[k, 0] = i
                            events[k, 1] = wall_since[i]
                            events[k, 2] = step
                            events[k, 3] = evaluated_velocity(stacked, vel, accel, i, 0,
                                                              inv_dt)
                            events[k, 4] = evaluated_velocity(stacked, vel, accel, i, 1,
                                                              inv_dt)
                            events[k, 5] = wall_last[i, 1]
                            events[k, 6] = wall_last[i, 3]
                            n_events[0] = k + 1
                        wall_since[i] = -1
        touched[:] = False
    return worst, worst_i
