# SPDX-License-Identifier: MIT
"""Cell list -> flat half neighbour list (pairs i < j within ``cutoff``), rebuilt only on demand."""
import math

import numpy as np

from .contact import minimum_image
from .jit import kernel


@kernel(internal=True)
def cell_box(pos, size, period):
    """The box of ``pos`` (n, 2) [m] (y spanning [0, period) when ``period`` > 0) and the cell
    size [m]: ``size``, widened when sparse spheres span a large box, so that the cell count
    stays O(n). Returns (xmin, xmax, ymin, ymax, cell size)."""
    n = pos.shape[0]
    xmin = np.inf
    xmax = -np.inf
    ymin = np.inf
    ymax = -np.inf
    for i in range(n):
        xmin = min(xmin, pos[i, 0])
        xmax = max(xmax, pos[i, 0])
        ymin = min(ymin, pos[i, 1])
        ymax = max(ymax, pos[i, 1])
    if period > 0.0:
        ymin = 0.0
        ymax = period
    return xmin, xmax, ymin, ymax, max(size, math.sqrt((xmax - xmin + size) * (ymax - ymin + size)
                                                       / (4.0 * n)))


@kernel
def build_neighbours(pos, cutoff, period, start, pair_i, pair_j, track, since, spare_start,
                     spare_j, spare_since):
    """Write the pairs i < j closer than ``cutoff`` [m] into the flat list, row by row: pair
    p in [start[i], start[i + 1]) is (pair_i[p] = i, pair_j[p]).

    pos: (n, 2) [m]; period [m] along y, or 0 for no periodicity; start: (n + 1,) int64;
    pair_i, pair_j: (cap,) int64. With ``track`` the contact start steps ``since`` (cap,) of
    pairs that stay listed are carried over (-1: not in contact); the previous list is kept in
    the spare buffers (spare_start (n + 1,), spare_j, spare_since (cap,)) meanwhile.
    Returns False if more than cap pairs were found; the previous list is then left in place
    (with ``track``; without, the list is unusable), so nothing is lost by growing and
    rebuilding.
    """
    n = pos.shape[0]
    periodic = period > 0.0
    xmin, xmax, ymin, ymax, size = cell_box(pos, cutoff, period)
    ncx = int((xmax - xmin) / size) + 1
    if periodic:
        ncy = int(period / size)
        if ncy < 3:
            ncy = 1  # every y-neighbour cell would be the same cell: scan it once
        cell_h = period / ncy
    else:
        ncy = int((ymax - ymin) / size) + 1
        cell_h = size
    head = np.full(ncx * ncy, -1, dtype=np.int64)
    nxt = np.empty(n, dtype=np.int64)
    cx = np.empty(n, dtype=np.int64)
    cy = np.empty(n, dtype=np.int64)
    for i in range(n):
        a = int((pos[i, 0] - xmin) / size)
        b = int((pos[i, 1] - ymin) / cell_h)
        a = min(max(a, 0), ncx - 1)
        b = min(max(b, 0), ncy - 1)
        cx[i] = a
        cy[i] = b
        c = a * ncy + b
        nxt[i] = head[c]
        head[c] = i
    cut2 = cutoff * cutoff
    cap = pair_j.shape[0]
    if track:
        # keep the previous list: its rows give the start steps of pairs still listed
        for i in range(n + 1):
            spare_start[i] = start[i]
        for p in range(start[n]):
            spare_j[p] = pair_j[p]
            spare_since[p] = since[p]
    dys = np.array([-1, 0, 1]) if ncy >= 3 else np.array([0])
    k = 0
    for i in range(n):
        start[i] = k
        row = k
        xi = pos[i, 0]
        yi = pos[i, 1]
        for da in range(-1, 2):
            a = cx[i] + da
            if a < 0 or a >= ncx:
                continue
            for db in dys:
                b = cy[i] + db
                if periodic:  # wrapped by compares: an integer % is a division (~20 % of a build)
                    if b < 0:
                        b += ncy
                    elif b >= ncy:
                        b -= ncy
                elif b < 0 or b >= ncy:
                    continue
                j = head[a * ncy + b]
                while j >= 0:
                    if j > i:
                        dx = xi - pos[j, 0]
                        dy = yi - pos[j, 1]
                        if periodic:
                            dy = minimum_image(dy, period)
                        if dx * dx + dy * dy < cut2:
                            if k < cap:
                                pair_i[k] = i
                                pair_j[k] = j
                            k += 1
                    j = nxt[j]
        if track and k <= cap:
            for q in range(row, k):
                j = pair_j[q]
                s = -1
                for p in range(spare_start[i], spare_start[i + 1]):
                    if spare_j[p] == j:
                        s = spare_since[p]
                        break
                since[q] = s
    if k > cap:
        if track:  # put the previous list back
            for i in range(n + 1):
                start[i] = spare_start[i]
            for p in range(start[n]):
                pair_j[p] = spare_j[p]
                since[p] = spare_since[p]
            for i in range(n):
                for p in range(start[i], start[i + 1]):
                    pair_i[p] = i
        else:
            start[n] = 0
        return False
    start[n] = k
    return True
