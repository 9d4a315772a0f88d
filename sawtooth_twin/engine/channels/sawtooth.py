# SPDX-License-Identifier: MIT
"""The sawtooth channel of the paper: teeth on both walls, the left wall shifted.

Walking along +y, the right wall (x > 0) goes from a tooth tip at (w/2, kL) out to the depth h
along the short face (angle alpha with the x axis; alpha = 0: perpendicular to the axis), then
back to the next tip at (w/2, (k+1)L) along the long face (angle beta with the x axis), so
L = h (tan beta + tan alpha). The left wall is its mirror image x -> -x, moved along y by
shift * L. The cells thus narrow towards +y, and the spheres drift towards -y, as in the
paper's Fig. 1(b). One cell is packed by the swelling search (``packing.py``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar, Mapping

import numpy as np

from ...errors import SceneError
from ..bounds import Bound, Reader
from .base import Channel
from .packing import swelling_packing

# What one cell may hold, in sphere areas pi R^2 (cell area / pi R^2), so that packing it stays
# bounded: the packer relaxes every candidate count from seeded restarts, at a cost that grows
# steeply with the count (the standard cell, 28 sphere areas: 2 s; fig4's alpha = 72 deg cell,
# 56: 9 s; 80: over a minute). Its work budget (packing.PACKING_BUDGET) refuses the odd shape
# within this bound that would take longer still.
MAX_CELL_AREAS = 60.0


@dataclass(frozen=True)
class SawtoothChannel(Channel):
    """``cells`` cells of passage width ``passage_width`` w and tooth depth ``depth`` h [m],
    short and long faces at ``alpha`` and ``beta`` [rad] to the x axis, the left wall shifted
    by ``shift`` * L along y."""

    cells: int = 10
    passage_width: float = 0.0
    depth: float = 0.0
    alpha: float = 0.0
    beta: float = 0.0
    shift: float = 0.0

    shape: ClassVar[str] = "sawtooth"
    keys: ClassVar[tuple[str, ...]] = ("cells", "passage_width", "depth", "alpha_deg",
                                       "beta_deg", "shift")
    bounds: ClassVar[Mapping[str, Bound]] = {
        "channel.passage_width": Bound(0.0, 10.0, "m", "a table-top channel", lo_open=True),
        "channel.depth": Bound(0.0, 10.0, "m", "a table-top channel", lo_open=True),
    }
    number_keys: ClassVar[tuple[str, ...]] = ("cells", "passage_width", "depth")

    @classmethod
    def from_block(cls, block: Mapping[str, Any], read: Reader) -> SawtoothChannel:
        """The channel of a ``channel: {shape: sawtooth, ...}`` block (angles in degrees)."""
        beta_deg = read.number(block, "beta_deg", "channel", lo=0.0, hi=89.0, lo_open=True,
                               default=72.0)
        return cls(
            cells=read.integer(block, "cells", "channel", lo=1, default=10),
            passage_width=read.number(block, "passage_width", "channel"),
            depth=read.number(block, "depth", "channel"),
            alpha=math.radians(read.number(block, "alpha_deg", "channel", lo=0.0, hi=beta_deg,
                                           default=0.0)),
            beta=math.radians(beta_deg),
            shift=read.number(block, "shift", "channel", lo=0.0, hi=1.0, default=0.0))

    @property
    def cell_length(self) -> float:
        """L = depth (tan beta + tan alpha) [m]."""
        return self.depth * (math.tan(self.beta) + math.tan(self.alpha))

    @property
    def cell_area(self) -> float:
        """[m^2] inside one cell: the mean of the wall profile is w/2 + h/2."""
        return (self.passage_width + self.depth) * self.cell_length

    @property
    def left_shift(self) -> float:
        """shift * L [m]."""
        return self.shift * self.cell_length

    @property
    def margin_cells(self) -> int:
        """Two cells beyond each end (the shifted wall starts up to one cell early)."""
        return 2

    @property
    def lengthen(self) -> str:
        """What makes a cell longer."""
        return "channel.depth, beta_deg or alpha_deg: L = depth (tan beta + tan alpha)"

    def check(self, radius: float) -> None:
        """The angles and the shift in range (also for a channel built in code, which no
        parser read), the passage wider than a sphere, one cell at most MAX_CELL_AREAS sphere
        areas."""
        beta, alpha = math.degrees(self.beta), math.degrees(self.alpha)
        if not 0.0 < beta <= 89.0:
            raise SceneError(f"channel.beta_deg = {beta:g} is outside the allowed range (0, 89]")
        if not 0.0 <= alpha <= beta:
            raise SceneError(f"channel.alpha_deg = {alpha:g} is outside the allowed range "
                             f"[0, beta_deg = {beta:g}]")
        if not 0.0 <= self.shift <= 1.0:
            raise SceneError(f"channel.shift = {self.shift:g} is outside the allowed range [0, 1]")
        d = 2 * radius
        if self.passage_width <= d:
            raise SceneError(f"channel.passage_width = {self.passage_width:g} m is too narrow "
                             f"for a sphere of diameter {d:g} m to pass; allowed: "
                             f"passage_width > {d:g}")
        self.check_area(radius, MAX_CELL_AREAS,
                        f"a sawtooth cell of passage_width {self.passage_width:g} m, depth "
                        f"{self.depth:g} m and length {self.cell_length:.4g} m (depth x "
                        "(tan beta + tan alpha))")

    def right_wall(self, first: int, last: int) -> np.ndarray:
        """Tip, corner, tip, ... from cell ``first`` to cell ``last`` (exclusive) [m]."""
        w, h, L = self.passage_width, self.depth, self.cell_length
        pts = []
        for k in range(first, last):
            pts.append((w / 2, k * L))
            pts.append((w / 2 + h, k * L + h * math.tan(self.alpha)))
        pts.append((w / 2, last * L))
        return np.array(pts, dtype=np.float64)

    def right_profile(self, y: np.ndarray) -> np.ndarray:
        """x [m] of the right wall at y [m]: the short face, then the long one."""
        w, h, L = self.passage_width, self.depth, self.cell_length
        y_short = h * math.tan(self.alpha)
        u = np.mod(y, L)
        long_x = w / 2 + h - (u - y_short) / math.tan(self.beta)
        short_x = w / 2 + u / math.tan(self.alpha) if self.alpha > 0 else long_x
        return np.where(u < y_short, short_x, long_x)

    def packed_sites(self, radius: float) -> np.ndarray:
        """The swelling search's packing of one cell (kept on disk)."""
        what = (f"passage_width {self.passage_width:g} m, depth {self.depth:g} m, alpha_deg "
                f"{math.degrees(self.alpha):.4g}, beta_deg {math.degrees(self.beta):.4g}, "
                f"shift {self.shift:g}")
        return swelling_packing(self, radius, what=what, advice=(
            "short, deep cells cost most: lengthen the cell with beta_deg, or make it "
            "shallower"))
