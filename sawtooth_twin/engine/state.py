# SPDX-License-Identifier: MIT
"""The dynamic state of a simulation: a small dataclass of arrays."""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from .kernels.layout import StateArrays


def subnormal_count(a: np.ndarray) -> int:
    """Number of subnormal entries of a float array."""
    mag = np.abs(a)
    return int(np.count_nonzero((mag > 0) & (mag < np.finfo(a.dtype).tiny)))


@dataclass
class State:
    """The state of n spheres with a K-deep derivative stack.

    trans: (K, n, 2) [m] scaled derivatives r_k = dt^k/k! d^k x/dt^k of the positions (r_0 is
    wrapped into [0, period) along y).
    rot: (K, n, 2) [rad] the same for the integrated spin angle (r_1 / dt is the spin w_x, w_y
    [rad/s]); up to date for sliding spheres only: a rolling sphere's spin is slaved to its
    translation (see ``kernels.base.slave_spin``).
    anchor: (n, 2) [rad] the constant of a rolling sphere's spin angle.
    image: (n,) int64 periodic images crossed along y.
    rolling: (n,) bool base contact mode; slip_u: (n, 2) unit slip direction of sliding spheres.
    wall_since: (n,) int64 step at which the current side-wall contact began (-1: none).
    wall_last: (n, 4) the deepest two wall items of each sphere's latest step in side-wall
    contact (see ``kernels.walls.wall_item_forces``): the face its contact ends on.
    step: (1,) int64 steps done.
    """
    trans: np.ndarray
    rot: np.ndarray
    anchor: np.ndarray
    image: np.ndarray
    rolling: np.ndarray
    slip_u: np.ndarray
    wall_since: np.ndarray
    wall_last: np.ndarray
    step: np.ndarray

    def subnormal_counts(self) -> dict[str, int]:
        """Entries of each floating-point array that are subnormal (nonzero, below the smallest
        normal double): the kernel keeps them all zero or normal, as subnormal arithmetic costs
        about a hundred times more on some CPUs."""
        return {f.name: subnormal_count(getattr(self, f.name)) for f in fields(self)
                if getattr(self, f.name).dtype.kind == "f"}

    def kernel_arrays(self) -> StateArrays:
        """The arrays the step kernel advances (views, not copies; ``step`` is passed apart)."""
        return StateArrays(self.trans, self.rot, self.anchor, self.image, self.rolling,
                           self.slip_u, self.wall_since, self.wall_last)

    def copy(self) -> "State":
        """A deep copy (every array copied)."""
        return State(**{f.name: getattr(self, f.name).copy() for f in fields(self)})

    def restore(self, other: "State") -> None:
        """Overwrite these arrays in place with ``other``'s values."""
        for f in fields(self):
            getattr(self, f.name)[...] = getattr(other, f.name)
