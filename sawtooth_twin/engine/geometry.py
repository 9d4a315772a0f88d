# SPDX-License-Identifier: MIT
"""Channel geometry: wall polylines, per-bin wall lookup, the inside test, capacity and placement.

One source of truth: the engine's wall arrays, the node's markers, the replay and the reports all
take the walls from :func:`channel_geometry`. Everything here works from a shape's right-wall
polyline and profile (``channels/``), whatever the shape: the left wall is the right one
mirrored (x -> -x) and moved along y by the shape's ``left_shift``.

Frame: the channel axis is y (periodic over ``period``), the shaking direction is x.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from ..errors import SceneError
from .kernels.layout import WallArrays
from .neighbours import SKIN_FRACTION

if TYPE_CHECKING:  # a type only: the shapes import this module to build their walls
    from .channels import Channel

_EPS = 1e-12
# The face a side-wall contact ends on (ChannelGeometry.contact_faces): a sawtooth wall's long
# face (beta) or short face (alpha), a tooth tip (the vertex at |x| = w/2), a corner (the
# vertex at the depth), or the wall of a straight channel.
FACES = ("long", "short", "tip", "corner", "flat")
LONG, SHORT, TIP, CORNER, FLAT = range(len(FACES))
# The wall lookup keeps one bin per radius along the corridor on each side.
MAX_CORRIDOR_RADII = 200_000.0


@dataclass(frozen=True)
class Walls:
    """Wall segments and vertices (see ``kernels.layout.WallArrays`` for the layout).

    arrays: the kernel's view; bin_size [m] of the y bins over [0, period); x_clear [m]: no wall
    point has |x| < x_clear. seg_a, seg_e, seg_len are the segments (m, 2), (m, 2), (m,) [m].
    seg_face (m,), vert_face (k,): index into FACES of each segment and vertex;
    seg_joins_corner (m,) bool: segment s and segment s + 1 meet at a corner vertex.
    """
    arrays: WallArrays
    bin_size: float
    x_clear: float
    seg_face: np.ndarray
    vert_face: np.ndarray
    seg_joins_corner: np.ndarray

    @property
    def seg_a(self) -> np.ndarray:
        """(m, 2) [m] start point of every wall segment."""
        return self.arrays.seg_a

    @property
    def seg_e(self) -> np.ndarray:
        """(m, 2) unit direction of every wall segment."""
        return self.arrays.seg_e

    @property
    def seg_len(self) -> np.ndarray:
        """(m,) [m] length of every wall segment."""
        return self.arrays.seg_len


@dataclass(frozen=True)
class ChannelGeometry:
    """Everything the engine and its users need to know about the channel's shape.

    polylines: list of (p, 2) [m] arrays, the walls over one full period (for display).
    period [m]; cell_length [m]; cells; max_per_cell: spheres of a dense packing of one cell;
    cell_sites: (max_per_cell, 2) [m] centres of that packing in cell 0.
    """
    channel: Channel
    radius: float
    polylines: tuple
    walls: Walls
    period: float
    cell_length: float
    cells: int
    cell_sites: np.ndarray

    @property
    def max_per_cell(self) -> int:
        """The most spheres one cell holds (its dense packing's count)."""
        return len(self.cell_sites)

    @property
    def capacity(self) -> int:
        """The most spheres the whole channel holds."""
        return self.max_per_cell * self.cells

    def all_sites(self) -> np.ndarray:
        """(capacity, 2) [m]: the dense packing repeated in every cell."""
        shifts = np.arange(self.cells)[:, None] * self.cell_length
        sites = np.repeat(self.cell_sites[None], self.cells, axis=0).copy()
        sites[..., 1] += shifts
        return sites.reshape(-1, 2)

    def right_profile(self, y: np.ndarray) -> np.ndarray:
        """x of the right wall at height y [m] (the wall is a function of y)."""
        return self.channel.right_profile(np.asarray(y))

    def clearance(self, points: np.ndarray) -> np.ndarray:
        """Signed distance [m] of each point to the nearest wall: negative outside the channel."""
        return wall_clearance(self.channel, self.walls, np.asarray(points, dtype=np.float64))

    def contact_faces(self, wall_events: np.ndarray) -> np.ndarray:
        """The face (a name of FACES) on which each side-wall contact of ``wall_events``
        ((k, 7), ``Simulator.wall_events``) ended: that of the wall item with the largest
        overlap in the contact's last step in contact, or ``corner`` when that step overlapped
        both faces of one pocket. (A corner vertex is never felt from inside the channel: a
        sphere in a corner touches both faces. Overlap rather than force ranks the items
        because the clamp zeroes the force over the end of a damped contact.)"""
        ev = np.asarray(wall_events, dtype=np.float64).reshape(-1, 7)
        best, other = ev[:, 5].astype(np.int64), ev[:, 6].astype(np.int64)
        w = self.walls
        codes = np.empty(len(ev), np.int64)
        seg = best >= 0
        codes[seg] = w.seg_face[best[seg]]
        codes[~seg] = w.vert_face[-1 - best[~seg]]
        lo, hi = np.minimum(best, other), np.maximum(best, other)
        corner = (lo >= 0) & (hi == lo + 1)
        corner[corner] = w.seg_joins_corner[lo[corner]]
        codes[corner] = CORNER
        return np.array(FACES)[codes]

    def contact_sides(self, wall_events: np.ndarray) -> np.ndarray:
        """+1 for each side-wall contact of ``wall_events`` ((k, 7), ``Simulator.wall_events``)
        that ended on the right wall (x > 0), -1 on the left: the side of the wall item with
        the largest overlap in its last step in contact (a segment's by its midpoint)."""
        ev = np.asarray(wall_events, dtype=np.float64).reshape(-1, 7)
        best = ev[:, 5].astype(np.int64)
        w = self.walls
        x = np.empty(len(ev))
        seg = best >= 0
        x[seg] = w.seg_a[best[seg], 0] + 0.5 * w.seg_len[best[seg]] * w.seg_e[best[seg], 0]
        x[~seg] = w.arrays.vert_p[-1 - best[~seg], 0]
        return np.where(x > 0.0, 1.0, -1.0)

    def check_inside(self, positions: np.ndarray) -> None:
        """Raise SceneError if a sphere centred at ``positions`` would cut a wall."""
        c = self.clearance(positions)
        bad = np.flatnonzero(c < self.radius * (1.0 - 1e-9))
        if len(bad):
            i = int(bad[0])
            raise SceneError(f"particles.positions[{i}] = {positions[i].tolist()} is {c[i]:.4g} m "
                             f"from a wall; allowed: inside the channel, at least the radius "
                             f"{self.radius:g} m from every wall")


def wall_polylines(ch: Channel, first: int, last: int) -> list[np.ndarray]:
    """[right, left] (p, 2) [m]: the walls from cell ``first`` to cell ``last`` (exclusive)."""
    right = ch.right_wall(first, last)
    left = right.copy()
    left[:, 0] *= -1.0
    left[:, 1] += ch.left_shift
    return [right, left]


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def build_walls(ch: Channel, radius: float) -> Walls:
    """The walls of ``ch`` laid out for the kernel, with lookup bins for spheres of ``radius``
    [m]."""
    period = ch.period
    # Extra cells on each side: a sphere near y = 0 or y = period meets real segments and
    # vertices, so the kernel never shifts walls.
    extra = ch.margin_cells
    lines = wall_polylines(ch, -extra, ch.cells + extra)
    seg_a, seg_b, vp, e1, e2, seg_face, vert_face, joins = [], [], [], [], [], [], [], []
    for pts in lines:
        seg_a.append(pts[:-1])
        seg_b.append(pts[1:])
        # walking along the polyline, the short face leads away from the axis, the long one
        # back; the tips are the vertices nearest the axis
        ax, bx = np.abs(pts[:-1, 0]), np.abs(pts[1:, 0])
        seg_face.append(np.where(bx > ax + _EPS, SHORT, np.where(bx < ax - _EPS, LONG, FLAT)))
        inner = np.abs(pts[1:-1, 0])
        faces = np.where(inner <= np.abs(pts[:, 0]).min() + _EPS, TIP, CORNER)
        vert_face.append(faces)
        joins.append(np.append(faces == CORNER, False))  # the last segment joins nothing
        if len(pts) > 2:
            vp.append(pts[1:-1])
            e1.append(_unit(pts[:-2] - pts[1:-1]))
            e2.append(_unit(pts[2:] - pts[1:-1]))
    seg_a, seg_b = np.concatenate(seg_a), np.concatenate(seg_b)
    d = seg_b - seg_a
    seg_len = np.linalg.norm(d, axis=1)
    seg_e = d / seg_len[:, None]
    if vp:
        vert_p, vert_e1, vert_e2 = np.concatenate(vp), np.concatenate(e1), np.concatenate(e2)
    else:
        vert_p = vert_e1 = vert_e2 = np.zeros((0, 2))

    nbins = max(1, int(period / radius))
    bin_size = period / nbins
    # A slot lists what comes within R + skin of its y range: the per-sphere wall lists built
    # from it (kernels.walls.build_wall_items) must hold every wall point a sphere can touch
    # before the next rebuild.
    reach = wall_list_reach(radius) * (1.0 + 1e-6)
    seg_lo = np.minimum(seg_a[:, 1], seg_b[:, 1]) - reach
    seg_hi = np.maximum(seg_a[:, 1], seg_b[:, 1]) + reach
    seg_side = np.where(seg_a[:, 0] + seg_b[:, 0] >= 0.0, 0, 1)
    vert_side = np.where(vert_p[:, 0] >= 0.0, 0, 1)
    # Bin b spans [b, b + 1) * bin_size; an item goes into every bin its y range [lo, hi]
    # meets (hi >= y0 and lo <= y1), found by bisection of the monotonic bin edges: O(items),
    # where a scan of every item per bin cost 0.1 ms per bin at 1000 cells.
    bins = np.arange(nbins)
    y0, y1 = bins * bin_size, (bins + 1) * bin_size
    seg_start, seg_items, seg_slot = _bin_lists(seg_lo, seg_hi, seg_side, y0, y1)
    vert_start, vert_items, _ = _bin_lists(vert_p[:, 1] - reach, vert_p[:, 1] + reach, vert_side,
                                           y0, y1)
    x_near = np.full(2 * nbins, np.inf)
    if len(seg_items):
        b = seg_slot % nbins
        np.minimum.at(x_near, seg_slot, _min_abs_x(seg_a[seg_items], seg_b[seg_items],
                                                   y0[b] - reach, y1[b] + reach))
    arrays = WallArrays(
        seg_a=seg_a, seg_e=seg_e, seg_n=np.stack([-seg_e[:, 1], seg_e[:, 0]], axis=1),
        seg_len=seg_len, vert_p=vert_p, vert_e1=vert_e1, vert_e2=vert_e2,
        seg_start=seg_start, seg_items=seg_items, vert_start=vert_start, vert_items=vert_items,
        x_near=x_near)
    x_clear = float(np.min(np.abs(np.concatenate(lines)[:, 0])))
    return Walls(arrays=arrays, bin_size=bin_size, x_clear=x_clear,
                 seg_face=np.concatenate(seg_face), vert_face=np.concatenate(vert_face),
                 seg_joins_corner=np.concatenate(joins))


def wall_list_reach(radius: float) -> float:
    """Distance [m] within which a wall item enters a sphere's wall list: R + the skin."""
    return radius + SKIN_FRACTION * 2.0 * radius


def _bin_lists(lo: np.ndarray, hi: np.ndarray, side: np.ndarray, y0: np.ndarray,
               y1: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Items with y ranges [lo, hi] [m] on wall ``side`` (0 right, 1 left) -> the slots
    side * nbins + b of the bins [y0[b], y1[b]] they meet: (start (2 nbins + 1,), items, slot
    of each entry), CSR with the items of a slot in increasing order."""
    nbins = len(y0)
    first = np.searchsorted(y1, lo, side="left")   # the first bin with y1 >= lo
    last = np.searchsorted(y0, hi, side="right") - 1  # the last bin with y0 <= hi
    count = np.maximum(last - first + 1, 0)
    items = np.repeat(np.arange(len(lo)), count)
    offset = np.arange(len(items)) - np.repeat(np.cumsum(count) - count, count)
    slot = np.repeat(side * nbins + first, count) + offset
    order = np.lexsort((items, slot))
    items, slot = items[order], slot[order]
    start = np.zeros(2 * nbins + 1, np.int64)
    np.cumsum(np.bincount(slot, minlength=2 * nbins), out=start[1:])
    return start, items.astype(np.int64), slot


def _min_abs_x(a: np.ndarray, b: np.ndarray, y0: np.ndarray, y1: np.ndarray) -> np.ndarray:
    """Smallest |x| [m] of the part of each segment a-b (k, 2) with y in [y0, y1] (k,): |x| is
    linear along the segment, so it is the smaller of the ends of that part."""
    dy = b[:, 1] - a[:, 1]
    flat = np.abs(dy) < _EPS
    safe = np.where(flat, 1.0, dy)
    ta, tb = (y0 - a[:, 1]) / safe, (y1 - a[:, 1]) / safe
    t0 = np.where(flat, 0.0, np.maximum(np.minimum(ta, tb), 0.0))
    t1 = np.where(flat, 1.0, np.minimum(np.maximum(ta, tb), 1.0))
    dx = b[:, 0] - a[:, 0]
    return np.minimum(np.abs(a[:, 0] + t0 * dx), np.abs(a[:, 0] + t1 * dx))


def wall_clearance(ch: Channel, w: Walls, points: np.ndarray) -> np.ndarray:
    """Signed distance [m] from each point (n, 2) [m] to the nearest wall (negative outside)."""
    # Points against every segment, in chunks of about 2^20 point-segment pairs: the
    # temporaries stay near 50 MB whatever the number of points and cells.
    step = max(1, (1 << 20) // max(1, len(w.seg_len)))
    dist = np.concatenate([_nearest_segment(w, points[i:i + step])
                           for i in range(0, len(points), step)] or [np.zeros(0)])
    x, y = points[:, 0], points[:, 1]
    shift = ch.left_shift
    inside = (x < ch.right_profile(y)) & (x > -ch.right_profile(y - shift))
    return np.where(inside, dist, -dist)


def _nearest_segment(w: Walls, points: np.ndarray) -> np.ndarray:
    """Distance [m] from each point (n, 2) [m] to the nearest wall segment."""
    p = points[:, None, :]
    rel = p - w.seg_a[None]
    t = np.clip(np.einsum("nmk,mk->nm", rel, w.seg_e), 0.0, w.seg_len[None])
    closest = w.seg_a[None] + t[..., None] * w.seg_e[None]
    return np.linalg.norm(p - closest, axis=-1).min(axis=1)


def _check_channel(ch: Channel, radius: float) -> None:
    """The shape's own checks, then the corridor's: at most MAX_CORRIDOR_RADII long, and
    longer than two interaction ranges."""
    ch.check(radius)
    d = 2 * radius
    if ch.period > MAX_CORRIDOR_RADII * radius:
        raise SceneError(f"channel: the corridor (cells x cell length = {ch.period:.4g} m) is "
                         f"{ch.period / radius:.4g} sphere radii long; allowed: at most "
                         f"{MAX_CORRIDOR_RADII:g} radii (the wall lookup keeps one bin per radius)")
    # The pair kernel uses the minimum image along y: the corridor must be longer than two
    # interaction ranges (diameter plus the neighbour-list skin).
    if ch.period <= 2.0 * d * (1.0 + SKIN_FRACTION):
        raise SceneError(f"channel period {ch.period:g} m (channel.cells x cell length) is too "
                         f"short for spheres of diameter {d:g} m; allowed: more than "
                         f"{2 * d * (1 + SKIN_FRACTION):g} m (add cells, or lengthen the cell: "
                         f"{ch.lengthen})")


@lru_cache(maxsize=64)
def channel_geometry(ch: Channel, radius: float) -> ChannelGeometry:
    """The geometry of ``ch`` for spheres of ``radius`` [m] (cached: channels are frozen)."""
    _check_channel(ch, radius)
    walls = build_walls(ch, radius)
    sites = ch.cell_sites(radius, lambda pts: wall_clearance(ch, walls, pts))
    if len(sites) == 0:
        raise SceneError(f"the channel's cells ({ch.cell_length:.3g} m long) hold no sphere of "
                         f"radius {radius:g} m; allowed: cells a dense packing can put a sphere in "
                         "(deepen the teeth or widen the passage)")
    return ChannelGeometry(channel=ch, radius=radius,
                           polylines=tuple(wall_polylines(ch, 0, ch.cells)), walls=walls,
                           period=ch.period, cell_length=ch.cell_length, cells=ch.cells,
                           cell_sites=sites)
