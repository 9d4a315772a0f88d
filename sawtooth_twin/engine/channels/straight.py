# SPDX-License-Identifier: MIT
"""The straight channel: flat walls ``width`` apart, periodic over ``length`` (the benchmarks'
corridor). One cell is packed in hexagonal rows, computed, not searched."""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, ClassVar, Mapping

import numpy as np

from ...errors import SceneError
from ..bounds import Bound, Reader
from .base import Channel

# The row packer is analytic but tries every row count: its cost grows with (length / R)^2.
MAX_CELL_AREAS = 2000.0
MAX_CELL_RADII = 1000.0  # channel.length / R


@dataclass(frozen=True)
class StraightChannel(Channel):
    """``cells`` cells of flat walls ``width`` [m] apart, each ``length`` [m] long."""

    cells: int = 1
    width: float = 0.0
    length: float = 0.0

    shape: ClassVar[str] = "straight"
    keys: ClassVar[tuple[str, ...]] = ("cells", "width", "length")
    bounds: ClassVar[Mapping[str, Bound]] = {
        "channel.width": Bound(0.0, 10.0, "m", "a table-top channel", lo_open=True),
        "channel.length": Bound(0.0, 10.0, "m", "a table-top channel", lo_open=True),
    }
    number_keys: ClassVar[tuple[str, ...]] = ("cells", "width", "length")

    @classmethod
    def from_block(cls, block: Mapping[str, Any], read: Reader) -> StraightChannel:
        """The channel of a ``channel: {shape: straight, ...}`` block."""
        return cls(cells=read.integer(block, "cells", "channel", lo=1, default=1),
                   width=read.number(block, "width", "channel"),
                   length=read.number(block, "length", "channel"))

    @property
    def cell_length(self) -> float:
        """L = length [m]."""
        return self.length

    @property
    def cell_area(self) -> float:
        """[m^2] inside one cell."""
        return self.width * self.length

    @property
    def margin_cells(self) -> int:
        """The corridor's own length beyond each end."""
        return self.cells

    @property
    def lengthen(self) -> str:
        """What makes a cell longer."""
        return "channel.length"

    def check(self, radius: float) -> None:
        """Wider than a sphere; at most MAX_CELL_RADII radii long and MAX_CELL_AREAS sphere
        areas per cell."""
        d = 2 * radius
        if self.width <= d:
            raise SceneError(f"channel.width = {self.width:g} m is too narrow for a sphere of "
                             f"diameter {d:g} m; allowed: width > {d:g}")
        if self.length > MAX_CELL_RADII * radius:
            most = MAX_CELL_RADII * radius
            raise SceneError(f"channel.length = {self.length:g} m is {self.length / radius:.4g} "
                             f"sphere radii ({radius:g} m); allowed: at most "
                             f"{MAX_CELL_RADII:g} radii, i.e. {most:.4g} m (the packer "
                             "tries every row count; use more cells for a longer corridor)")
        self.check_area(radius, MAX_CELL_AREAS, f"a straight cell of width {self.width:g} m "
                                                f"and length {self.length:g} m")

    def right_wall(self, first: int, last: int) -> np.ndarray:
        """One segment from cell ``first`` to cell ``last`` [m]."""
        return np.array([[self.width / 2, first * self.length],
                         [self.width / 2, last * self.length]])

    def right_profile(self, y: np.ndarray) -> np.ndarray:
        """width / 2 [m] everywhere."""
        return np.full_like(y, self.width / 2, dtype=np.float64)

    def packed_sites(self, radius: float) -> np.ndarray:
        """Hexagonal rows: the best of the two lattice orientations."""
        return row_packing(float(self.width), float(self.length), float(radius))


@lru_cache(maxsize=64)
def row_packing(width: float, length: float, radius: float) -> np.ndarray:
    """Hexagonal rows [m] between flat walls at x = +-width/2 [m], periodic over ``length`` [m]:
    the best of rows along the axis and rows across it, each commensurate with the period."""
    span = width - 2.0 * radius  # room for the centres across the channel
    if span < 0.0 or length < 2.0 * radius:
        return np.zeros((0, 2))
    cands = [_rows_along_y(span, length, radius, n)
             for n in range(1, int(length / (2.0 * radius) * (1 + 1e-12)) + 1)]
    cands += [_rows_across(span, length, radius, m)
              for m in range(1, int(length / radius * (1 + 1e-12)) + 1)]
    out = max(cands, key=len).copy()  # first of the largest: deterministic
    out[:, 1] = np.mod(out[:, 1], length)
    out[out[:, 1] >= length, 1] = 0.0  # np.mod can round up to exactly L
    out = out[np.lexsort((out[:, 0], out[:, 1]))]
    out.setflags(write=False)
    return out


def _fit(extent: float, spacing: float) -> int:
    """How many points, ``spacing`` apart, fit in [0, extent] (exact fits count)."""
    return int(math.floor(extent / spacing * (1.0 + 1e-12))) + 1 if extent >= 0.0 else 0


def _rows_along_y(span: float, length: float, radius: float, n: int) -> np.ndarray:
    """Rows parallel to the axis with n spheres each, spaced a = L/n >= 2R so that a row closes
    on itself over the period; neighbouring rows are staggered by a/2 and as close as that
    allows. ``span`` [m]: the x range open to centres."""
    a = length / n
    # Adjacent rows: dx^2 + (a/2)^2 >= (2R)^2; rows two apart share their y values: dx >= R.
    dx = max(math.sqrt(max(4.0 * radius ** 2 - a ** 2 / 4.0, 0.0)), radius)
    rows = _fit(span, dx)
    x0 = -0.5 * (rows - 1) * dx  # the block of rows is centred across the channel
    pts = [(x0 + k * dx, (k % 2) * a / 2.0 + j * a) for k in range(rows) for j in range(n)]
    return np.array(pts, dtype=np.float64).reshape(-1, 2)


def _rows_across(span: float, length: float, radius: float, m: int) -> np.ndarray:
    """m rows perpendicular to the axis, b = L/m apart; in-row spacing c >= 2R. Rows closer
    than 2R alternate by c/2 (with c widened until neighbours are 2R apart), which needs an
    even m to close over the period and b >= R (rows two apart share their x values)."""
    b = length / m
    if b >= 2.0 * radius:
        c, stagger = 2.0 * radius, False
    elif m % 2 == 0 and b >= radius:
        c, stagger = max(2.0 * radius, 2.0 * math.sqrt(4.0 * radius ** 2 - b ** 2)), True
    else:
        return np.zeros((0, 2))
    offsets = (0.0, c / 2.0) if stagger else (0.0,)
    counts = [_fit(span - off, c) for off in offsets]
    # Centre the whole pattern: its x extent runs from 0 to the last centre of either row kind.
    extent = max(off + (cnt - 1) * c for off, cnt in zip(offsets, counts) if cnt > 0)
    x0 = -0.5 * extent
    pts = [(x0 + offsets[k % len(offsets)] + j * c, k * b)
           for k in range(m) for j in range(counts[k % len(offsets)])]
    return np.array(pts, dtype=np.float64).reshape(-1, 2)


