# SPDX-License-Identifier: MIT
"""The closest pair of points, optionally periodic along y, in O(n log n) (a k-d tree), for the
checks of explicit positions, packings and reports (the engine's own lists are in kernels/)."""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree


def closest_pair(points: np.ndarray, cutoff: float, period: float | None = None
                 ) -> tuple[int, int, float] | None:
    """(i, j, distance [m]) of the closest pair closer than ``cutoff`` [m], i < j, or None.
    points: (n, 2) [m]; with ``period`` [m] distances along y use the nearest image, which needs
    period >= 2 cutoff (otherwise a pair could be close through two images)."""
    pts = np.asarray(points, dtype=np.float64)
    if len(pts) < 2:
        return None
    x = pts[:, 0] - pts[:, 0].min()
    if period is None:
        tree = cKDTree(np.c_[x, pts[:, 1]])
    else:
        if period < 2.0 * cutoff:
            raise ValueError(f"period {period:g} m is below twice the cutoff {cutoff:g} m")
        y = np.mod(pts[:, 1], period)
        y[y >= period] = 0.0  # np.mod can round up to the period itself
        # x padded by more than the cutoff so it never wraps: only y is periodic
        tree = cKDTree(np.c_[x, y], boxsize=[x.max() + 3.0 * cutoff, period])
    ij = tree.query_pairs(cutoff, output_type="ndarray")
    if len(ij) == 0:
        return None
    sep = pts[ij[:, 0]] - pts[ij[:, 1]]
    if period is not None:
        sep[:, 1] -= period * np.round(sep[:, 1] / period)
    dist = np.hypot(sep[:, 0], sep[:, 1])
    k = int(np.argmin(dist))
    i, j = sorted(int(v) for v in ij[k])
    return i, j, float(dist[k])
