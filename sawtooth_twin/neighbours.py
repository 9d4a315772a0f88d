"""The neighbour list: explicit state with its own rebuild rule.

Rule: the half list holds every pair closer than d (1 + SKIN_FRACTION), and each sphere's wall
list every wall segment and vertex closer than R + skin; both are rebuilt (from a cell list and
the channel's y slots, O(n)) before the step in which some sphere has moved more than half the
skin since the last build, or has wrapped around the periodic corridor (its wall list names the
walls at its old image), so no contact can begin unlisted.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

SKIN_FRACTION = 0.1
INITIAL_MAX_NEIGHBOURS = 16
INITIAL_MAX_WALL_ITEMS = 8


@dataclass
class NeighbourList:
    """The pair and wall lists of n spheres.

    nbr: (n, maxn) int64 partner indices j > i; count: (n,) int64.
    start_step: (n, maxn) int64 step at which a listed pair came into contact (-1: not in
    contact).
    wall_items: (n, maxw) int64 wall segments s >= 0 and vertices -1 - v near each sphere;
    wall_count: (n,) int64.
    ref_positions: (n, 2) [m] unwrapped positions at the last build.
    stale: (1,) bool, rebuild before the next step; builds: (1,) int64 builds so far.
    """
    nbr: np.ndarray
    count: np.ndarray
    start_step: np.ndarray
    wall_items: np.ndarray
    wall_count: np.ndarray
    ref_positions: np.ndarray
    stale: np.ndarray
    builds: np.ndarray

    @classmethod
    def empty(cls, n: int, maxn: int = INITIAL_MAX_NEIGHBOURS,
              maxw: int = INITIAL_MAX_WALL_ITEMS) -> "NeighbourList":
        return cls(nbr=np.zeros((n, maxn), np.int64), count=np.zeros(n, np.int64),
                   start_step=np.full((n, maxn), -1, np.int64),
                   wall_items=np.zeros((n, maxw), np.int64), wall_count=np.zeros(n, np.int64),
                   ref_positions=np.zeros((n, 2)), stale=np.ones(1, np.bool_),
                   builds=np.zeros(1, np.int64))

    def copy(self) -> "NeighbourList":
        return NeighbourList(**{f.name: getattr(self, f.name).copy() for f in fields(self)})

    def grown(self) -> "NeighbourList":
        """The same list with room for twice as many neighbours and wall items (to be
        rebuilt; contact start steps are kept)."""
        n, maxn = self.nbr.shape
        bigger = NeighbourList.empty(n, 2 * maxn, 2 * self.wall_items.shape[1])
        bigger.count[:] = self.count
        bigger.nbr[:, :maxn] = self.nbr
        bigger.start_step[:, :maxn] = self.start_step
        bigger.builds[:] = self.builds
        bigger.stale[:] = True
        return bigger
