# SPDX-License-Identifier: MIT
"""The spheres' order in memory: explicit state with its own re-sort rule.

Rule: at the first neighbour-list rebuild at least ``RESORT_STEPS`` steps after the last
re-sort (or the start), just before that rebuild, the kernel permutes every per-sphere array
into a cell order along the channel (``kernels/reorder.py``: cells of one list cutoff, y major),
so that the spheres a sphere's pairs name lie a few slots away and the force loops stay in the
L1 cache. The list built right after is in the new slots, and the pair list's contact history
and the not yet drained events are renumbered first, so nothing is lost. Being decided by the
step count and the rebuild rule only, the re-sorts fall on the same steps however a run is cut
into calls (bit-identical reruns).

Why at a rebuild and every ``RESORT_STEPS``: a rebuild rewrites the lists anyway, so a re-sort
there costs only the permutation (one pass over the ~40 numbers of each sphere, about one list
build); the order decays only as spheres trade places, over many rebuilds (the standard scene
rebuilds every few hundred steps), so re-sorting more often buys nothing. LAMMPS's default
(atom_modify sort) is every 1000 steps as well.

The user never sees the slots: ``ids[k]`` is the user's number of the sphere in slot k, and the
Simulator translates every array, event and error it hands out (and every state it takes in).
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from .kernels.layout import OrderArrays

RESORT_STEPS = 1000


@dataclass
class SphereOrder:
    """ids: (n,) int64 user number of the sphere in each kernel slot (a permutation of 0..n-1);
    last_sort: (1,) int64 step of the last re-sort (0 at the start); sorts: (1,) int64 re-sorts
    so far."""
    ids: np.ndarray
    last_sort: np.ndarray
    sorts: np.ndarray

    @classmethod
    def identity(cls, n: int) -> "SphereOrder":
        """The order of a fresh simulation: slot k holds sphere k."""
        return cls(ids=np.arange(n, dtype=np.int64), last_sort=np.zeros(1, np.int64),
                   sorts=np.zeros(1, np.int64))

    def kernel_arrays(self) -> OrderArrays:
        """The arrays as the step kernel reads and updates them (views, not copies)."""
        return OrderArrays(self.ids, self.last_sort, self.sorts)

    def copy(self) -> "SphereOrder":
        """A deep copy (every array copied)."""
        return SphereOrder(**{f.name: getattr(self, f.name).copy() for f in fields(self)})

    def to_user(self, a: np.ndarray, axis: int = 0) -> np.ndarray:
        """``a`` with its sphere axis ``axis`` from slot order into the user's order (a new
        array)."""
        out = np.empty_like(a)
        index = [slice(None)] * a.ndim
        index[axis] = self.ids
        out[tuple(index)] = a
        return out

    def to_slots(self, a: np.ndarray, axis: int = 0) -> np.ndarray:
        """``a`` with its sphere axis ``axis`` from the user's order into slot order (a new
        array)."""
        return np.take(a, self.ids, axis=axis)
