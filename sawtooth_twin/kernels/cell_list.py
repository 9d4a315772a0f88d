"""Cell list -> half neighbour list (pairs i < j within ``cutoff``), rebuilt only on demand."""
import math

import numpy as np

from ..jit import kernel
from .contact import minimum_image


@kernel
def build_neighbours(pos, cutoff, period, nbr, nbr_count, track, nbr_start_step):
    """Fill ``nbr[i, :nbr_count[i]]`` with the j > i closer than ``cutoff`` [m].

    pos: (n, 2) [m]; period [m] along y, or 0 for no periodicity; nbr: (n, maxn) int64;
    nbr_count: (n,) int64. With ``track`` the contact start steps ``nbr_start_step`` (n, maxn)
    of pairs that stay listed are carried over (-1: not in contact).
    Returns False if some particle has more than maxn neighbours (nothing usable then).
    """
    n = pos.shape[0]
    maxn = nbr.shape[1]
    if track:
        old_nbr = nbr.copy()
        old_count = nbr_count.copy()
        old_start = nbr_start_step.copy()
    xmin = np.inf
    xmax = -np.inf
    ymin = np.inf
    ymax = -np.inf
    for i in range(n):
        xmin = min(xmin, pos[i, 0])
        xmax = max(xmax, pos[i, 0])
        ymin = min(ymin, pos[i, 1])
        ymax = max(ymax, pos[i, 1])
    periodic = period > 0.0
    if periodic:
        ymin = 0.0
        ymax = period
    # Cells at least one cutoff wide; widened when sparse spheres span a large box.
    size = max(cutoff, math.sqrt((xmax - xmin + cutoff) * (ymax - ymin + cutoff) / (4.0 * n)))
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
    ok = True
    dys = np.array([-1, 0, 1]) if ncy >= 3 else np.array([0])
    for i in range(n):
        cnt = 0
        xi = pos[i, 0]
        yi = pos[i, 1]
        for da in range(-1, 2):
            a = cx[i] + da
            if a < 0 or a >= ncx:
                continue
            for db in dys:
                b = cy[i] + db
                if periodic:
                    b = (b + ncy) % ncy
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
                            if cnt < maxn:
                                nbr[i, cnt] = j
                            cnt += 1
                    j = nxt[j]
        if cnt > maxn:
            ok = False
        nbr_count[i] = min(cnt, maxn)
        if track:
            for q in range(nbr_count[i]):
                j = nbr[i, q]
                s = -1
                for p in range(old_count[i]):
                    if old_nbr[i, p] == j:
                        s = old_start[i, p]
                        break
                nbr_start_step[i, q] = s
    return ok
