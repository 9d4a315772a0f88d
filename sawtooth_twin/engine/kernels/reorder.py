# SPDX-License-Identifier: MIT
"""Spatial re-sort of the spheres: every per-sphere array the kernel carries is permuted into a
cell order along the channel, so that neighbours lie near each other in memory; the pair list
and the buffered events are renumbered to match. The rule (when) is ``engine/ordering.py``.

Slots are the kernel's sphere indices; ``ids[k]`` is the user's number of the sphere in slot k.
A re-sort moves the sphere of old slot ``order[k]`` to slot k (``new_of[order[k]] = k``).
"""
import numpy as np

from .cell_list import cell_box
from .jit import kernel


@kernel(internal=True)
def cell_order(pos, size, period, order, new_of):
    """Slots by (y cell, x cell) of ``pos`` (n, 2) [m], cells about ``size`` [m] (widened when
    sparse spheres span a large box, so the cell count stays O(n)); y in [0, period) when
    ``period`` > 0. A counting sort, stable (spheres of one cell keep their relative order),
    O(n + cells). Writes order (n,) int64 (old slot of new slot k) and new_of (n,) int64."""
    n = pos.shape[0]
    xmin, xmax, ymin, ymax, size = cell_box(pos, size, period)
    ncx = int((xmax - xmin) / size) + 1
    ncy = int((ymax - ymin) / size) + 1
    key = np.empty(n, np.int64)
    count = np.zeros(ncx * ncy + 1, np.int64)
    for i in range(n):
        a = min(max(int((pos[i, 0] - xmin) / size), 0), ncx - 1)
        b = min(max(int((pos[i, 1] - ymin) / size), 0), ncy - 1)
        key[i] = b * ncx + a  # y major: the channel runs along y
        count[key[i] + 1] += 1
    for c in range(ncx * ncy):
        count[c + 1] += count[c]
    for i in range(n):
        k = count[key[i]]
        count[key[i]] += 1
        order[k] = i
        new_of[i] = k


@kernel(internal=True)
def gather_stack(a, order):
    """a (K, n, c) in place: a[:, k] = old a[:, order[k]]."""
    tmp = a.copy()
    for level in range(a.shape[0]):
        for k in range(a.shape[1]):
            o = order[k]
            for q in range(a.shape[2]):
                a[level, k, q] = tmp[level, o, q]


@kernel(internal=True)
def gather_rows(a, order):
    """a (n, c) in place: a[k] = old a[order[k]]."""
    tmp = a.copy()
    for k in range(a.shape[0]):
        o = order[k]
        for q in range(a.shape[1]):
            a[k, q] = tmp[o, q]


@kernel(internal=True)
def gather(a, order):
    """a (n,) in place: a[k] = old a[order[k]]."""
    tmp = a.copy()
    for k in range(a.shape[0]):
        a[k] = tmp[order[k]]


@kernel(internal=True)
def renumber_pairs(new_of, start, pair_i, pair_j, since, spare_start, spare_j, spare_since):
    """The flat pair list (``neighbours.NeighbourList``) in the new slots: each pair (i, j)
    becomes (new_of[i], new_of[j]) ordered i < j and filed in its row, with its contact start
    step, so the next build carries the contact history over by the new numbers. The spare
    buffers are scratch (a build overwrites them anyway)."""
    n = start.shape[0] - 1
    m = start[n]
    for i in range(n + 1):
        spare_start[i] = 0
    for p in range(m):
        a = new_of[pair_i[p]]
        b = new_of[pair_j[p]]
        lo = min(a, b)
        pair_i[p] = lo
        spare_j[p] = max(a, b)
        spare_since[p] = since[p]
        spare_start[lo + 1] += 1
    for i in range(n):
        spare_start[i + 1] += spare_start[i]
    for i in range(n + 1):
        start[i] = spare_start[i]
    for p in range(m):  # spare_start[lo]: the next free entry of row lo
        lo = pair_i[p]
        q = spare_start[lo]
        spare_start[lo] = q + 1
        pair_j[q] = spare_j[p]
        since[q] = spare_since[p]
    for i in range(n):
        for q in range(start[i], start[i + 1]):
            pair_i[q] = i


@kernel(internal=True)
def renumber_events(new_of, pair_events, n_pair, wall_events, n_wall):
    """The buffered (not yet drained) events in the new slots: columns i, j of the pair events
    (cap, 4) and i of the wall events (cap, 7); their counts (1,) int64."""
    for k in range(n_pair[0]):
        pair_events[k, 0] = new_of[int(pair_events[k, 0])]
        pair_events[k, 1] = new_of[int(pair_events[k, 1])]
    for k in range(n_wall[0]):
        wall_events[k, 0] = new_of[int(wall_events[k, 0])]


@kernel
def resort_spheres(spheres, ids, size, period, pairs, events):
    """Re-sort the spheres into :func:`cell_order` of their positions ``spheres[0][0]``:
    every per-sphere state array, ``ids`` (n,) int64, the pair list and the buffered events.

    spheres = (trans, rot, anchor, image, rolling, slip_u, wall_since, wall_last) as in
    ``layout.StateArrays``; pairs = (pair_start, pair_i, pair_j, pair_since, spare_start,
    spare_j, spare_since); events = (pair_events, n_pair, wall_events, n_wall). Not permuted,
    because the caller rebuilds or rewrites them before they are read: the wall list and the
    reference positions of the skin rule (a rebuild follows at once), the kernel's scratch
    arrays (written every step before they are read) and ``touched`` (all False)."""
    tr, rot, anchor, image, rolling, slip_u, wall_since, wall_last = spheres
    n = tr.shape[1]
    order = np.empty(n, np.int64)
    new_of = np.empty(n, np.int64)
    cell_order(tr[0], size, period, order, new_of)
    gather_stack(tr, order)
    gather_stack(rot, order)
    gather_rows(anchor, order)
    gather(image, order)
    gather(rolling, order)
    gather_rows(slip_u, order)
    gather(wall_since, order)
    gather_rows(wall_last, order)
    gather(ids, order)
    pair_start, pair_i, pair_j, pair_since, spare_start, spare_j, spare_since = pairs
    renumber_pairs(new_of, pair_start, pair_i, pair_j, pair_since, spare_start, spare_j,
                   spare_since)
    pair_events, n_pair, wall_events, n_wall = events
    renumber_events(new_of, pair_events, n_pair, wall_events, n_wall)
