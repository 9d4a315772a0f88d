# SPDX-License-Identifier: MIT
"""The neighbour list: explicit state with its own rebuild rule.

Rule: the half list holds every pair closer than d (1 + SKIN_FRACTION), and the wall list every
(sphere, wall segment or vertex) closer than R + skin; both are rebuilt (from a cell list and
the channel's y slots, O(n)) before the step in which some sphere has moved more than half the
skin since the last build, or has wrapped around the periodic corridor (its wall items name the
walls at its old image), so no contact can begin unlisted.

Both lists are flat (CSR, written sphere by sphere), so the force loops walk one list each
instead of n short rows of varying length (0 to 3 entries): with thousands of spheres the
branch predictor cannot learn the row lengths, and each row's end was a misprediction (pair
loop, standard scene, verlet: 12.5 -> 7.8 ns per sphere and step at 10,080 spheres, 7.1 -> 5.6
at 126).
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from .kernels.layout import ListArrays

SKIN_FRACTION = 0.1
# Initial capacities, per sphere (a half list within 1.1 d holds at most about 3 pairs per
# sphere without deep overlaps; a sphere has at most 3 wall items, most have none); overflow
# makes the kernel stop and the Simulator double them.
INITIAL_PAIRS_PER_SPHERE = 4
INITIAL_WALL_ITEMS_PER_SPHERE = 2
MIN_CAPACITY = 64


@dataclass
class NeighbourList:
    """The pair and wall lists of n spheres, flat, in rows by sphere.

    Pairs: pair_start (n + 1,) int64 row offsets: the pairs of sphere i are entries
    pair_start[i] to pair_start[i + 1] - 1 (pair_start[n] pairs in all) of pair_i, pair_j
    (cap,) int64, sphere indices with i < j (the kernel's slots, ``engine/ordering.py``: the
    Simulator's ``order.ids`` maps them to the user's numbers); pair_since (cap,) int64 the step at which a
    listed pair came into contact (-1: not in contact). spare_start, spare_j, spare_since:
    buffers of the same shapes that hold the previous list during a rebuild (contact start
    steps are carried over from it).
    Wall items: wall_start (n + 1,) int64 row offsets into wall_i (capw,) int64 (the sphere)
    and wall_item (capw,) int64 (segment s >= 0 or vertex -1 - v of the wall polylines).
    ref_positions: (n, 2) [m] positions at the last build, wrapped as the state holds them (a
    sphere that wraps makes the lists stale).
    stale: (1,) bool, rebuild before the next step; builds: (1,) int64 builds so far.
    """
    pair_start: np.ndarray
    pair_i: np.ndarray
    pair_j: np.ndarray
    pair_since: np.ndarray
    spare_start: np.ndarray
    spare_j: np.ndarray
    spare_since: np.ndarray
    wall_start: np.ndarray
    wall_i: np.ndarray
    wall_item: np.ndarray
    ref_positions: np.ndarray
    stale: np.ndarray
    builds: np.ndarray

    @classmethod
    def empty(cls, n: int, pair_capacity: int | None = None,
              wall_capacity: int | None = None) -> "NeighbourList":
        """Empty lists of n spheres (stale), capacities in entries (default: from the
        INITIAL_* constants, read at call time)."""
        if pair_capacity is None:
            pair_capacity = max(MIN_CAPACITY, INITIAL_PAIRS_PER_SPHERE * n)
        if wall_capacity is None:
            wall_capacity = max(MIN_CAPACITY, INITIAL_WALL_ITEMS_PER_SPHERE * n)
        return cls(pair_start=np.zeros(n + 1, np.int64),
                   pair_i=np.zeros(pair_capacity, np.int64),
                   pair_j=np.zeros(pair_capacity, np.int64),
                   pair_since=np.full(pair_capacity, -1, np.int64),
                   spare_start=np.zeros(n + 1, np.int64),
                   spare_j=np.zeros(pair_capacity, np.int64),
                   spare_since=np.full(pair_capacity, -1, np.int64),
                   wall_start=np.zeros(n + 1, np.int64),
                   wall_i=np.zeros(wall_capacity, np.int64),
                   wall_item=np.zeros(wall_capacity, np.int64),
                   ref_positions=np.zeros((n, 2)), stale=np.ones(1, np.bool_),
                   builds=np.zeros(1, np.int64))

    @property
    def pair_capacity(self) -> int:
        """How many pairs the list has room for."""
        return int(self.pair_j.shape[0])

    @property
    def pair_count(self) -> np.ndarray:
        """(n,) int64 listed pairs of each sphere (its row length)."""
        return np.diff(self.pair_start)

    @property
    def wall_count(self) -> np.ndarray:
        """(n,) int64 listed wall items of each sphere."""
        return np.diff(self.wall_start)

    def pairs(self) -> np.ndarray:
        """(k, 2) int64 the listed pairs (i, j), i < j, in list order."""
        k = int(self.pair_start[-1])
        return np.column_stack([self.pair_i[:k], self.pair_j[:k]])

    def kernel_arrays(self) -> ListArrays:
        """The lists as the step kernel reads and rebuilds them (views, not copies)."""
        return ListArrays(self.pair_start, self.pair_i, self.pair_j, self.pair_since,
                          self.spare_start, self.spare_j, self.spare_since, self.wall_start,
                          self.wall_i, self.wall_item, self.ref_positions, self.stale,
                          self.builds)

    def copy(self) -> "NeighbourList":
        """A deep copy (every array copied)."""
        return NeighbourList(**{f.name: getattr(self, f.name).copy() for f in fields(self)})

    def grown(self) -> "NeighbourList":
        """The same lists with room for twice as many pairs and wall items (to be rebuilt;
        contact start steps are kept: a failed build leaves the previous list in place)."""
        n = self.pair_start.shape[0] - 1
        bigger = NeighbourList.empty(n, 2 * self.pair_capacity, 2 * self.wall_i.shape[0])
        k = int(self.pair_start[-1])
        bigger.pair_start[:] = self.pair_start
        bigger.pair_i[:k] = self.pair_i[:k]
        bigger.pair_j[:k] = self.pair_j[:k]
        bigger.pair_since[:k] = self.pair_since[:k]
        bigger.builds[:] = self.builds
        bigger.stale[:] = True
        return bigger
