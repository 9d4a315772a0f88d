# SPDX-License-Identifier: MIT
"""What a channel shape is: a frozen dataclass of its lengths [m] and angles [rad] that knows
its scene keys, its wall polyline, its inside test and how to pack one cell.

A channel is a corridor along y (the shaking direction is x), periodic over ``cells`` cells of
length ``cell_length``. Its walls are two polylines: the right wall (x > 0), and the left wall,
its mirror image x -> -x moved along y by ``left_shift``. Everything built from the walls (the
kernel's wall arrays, the lookup bins, the clearance, the faces) is the same for every shape
and lives in ``geometry.py``.
"""
from __future__ import annotations

import math
from typing import Any, Callable, ClassVar, Mapping

import numpy as np

from ...errors import SceneError
from ..bounds import Bound, Reader
from .packing import cell_packing


class Channel:
    """Base of the channel shapes (``channels/<shape>.py``, listed in ``channels.SHAPES``).

    Class attributes: ``shape``, the scene's ``channel.shape``; ``keys``, its other scene keys;
    ``bounds``, the Bound of each of its length keys (``channel.<key>``); ``number_keys``, the
    fields checked against those bounds on a scene that did not come through the parser.
    """

    shape: ClassVar[str]
    keys: ClassVar[tuple[str, ...]]
    bounds: ClassVar[Mapping[str, Bound]]
    number_keys: ClassVar[tuple[str, ...]]
    cells: int

    @classmethod
    def from_block(cls, block: Mapping[str, Any], read: Reader) -> Channel:
        """The channel of a scene's ``channel`` block (its keys already known to be allowed
        for some shape; keys of another shape are refused here)."""
        raise NotImplementedError

    @property
    def cell_length(self) -> float:
        """L [m]."""
        raise NotImplementedError

    @property
    def cell_area(self) -> float:
        """[m^2] inside one cell, between its walls."""
        raise NotImplementedError

    @property
    def period(self) -> float:
        """Periodic length of the whole corridor [m]."""
        return self.cells * self.cell_length

    @property
    def left_shift(self) -> float:
        """[m] the left wall is the right one mirrored and moved this far along y."""
        return 0.0

    @property
    def margin_cells(self) -> int:
        """Cells of wall built beyond each end of the corridor, so that a sphere near y = 0 or
        y = period meets real segments and vertices (the kernel never shifts walls)."""
        raise NotImplementedError

    @property
    def lengthen(self) -> str:
        """The keys that lengthen a cell (for the message of a corridor that is too short)."""
        raise NotImplementedError

    def check(self, radius: float) -> None:
        """SceneError unless spheres of ``radius`` [m] pass the channel and one cell stays
        cheap to pack."""
        raise NotImplementedError

    def check_area(self, radius: float, limit: float, what: str) -> None:
        """SceneError unless one cell (``what``) holds at most ``limit`` sphere areas pi R^2."""
        areas = self.cell_area / (math.pi * radius ** 2)
        if areas > limit:
            raise SceneError(f"channel: {what} holds {areas:.4g} sphere areas (pi R^2 with "
                             f"particles.radius = {radius:g} m); allowed: at most {limit:g} "
                             "(packing a cell costs steeply more with its size; the standard "
                             "cell holds 28): use smaller cells, more of them")

    def right_wall(self, first: int, last: int) -> np.ndarray:
        """(p, 2) [m] the right wall's polyline from cell ``first`` to cell ``last``
        (exclusive)."""
        raise NotImplementedError

    def right_profile(self, y: np.ndarray) -> np.ndarray:
        """x [m] of the right wall at height y [m] (the wall is a function of y)."""
        raise NotImplementedError

    def packed_sites(self, radius: float) -> np.ndarray:
        """(n, 2) [m] the densest packing of cell 0 this shape's packer finds (read only,
        possibly shared: :meth:`cell_sites` copies and checks it)."""
        raise NotImplementedError

    def cell_sites(self, radius: float,
                   clearance: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
        """(n, 2) [m] sphere centres of a dense packing of one cell, checked against
        ``clearance`` (see :func:`.packing.cell_packing`)."""
        return cell_packing(self, radius, clearance)
