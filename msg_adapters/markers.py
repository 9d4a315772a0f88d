# SPDX-License-Identifier: MIT
"""Channel geometry <-> visualization_msgs/MarkerArray.

Namespace "walls": one LINE_STRIP per wall polyline (ids 0, 1, ...); namespace "cells": one
LINE_LIST (id 0) holding the cell boundaries as segments (left out when there are none). Every
marker has the identity pose, so its points are in ``frame_id`` directly, and lives forever
(lifetime 0): publish once on a transient-local topic.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from geometry_msgs.msg import Point
from scipy.spatial.transform import Rotation
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from ._checks import finite, frame, points, positive
from .stamps import header_msg

WALL_COLOR = (0.85, 0.85, 0.85, 1.0)  # RGBA in [0, 1]
CELL_COLOR = (0.45, 0.55, 0.75, 0.6)


def _color(name: str, rgba) -> ColorRGBA:
    c = np.asarray(rgba, dtype=np.float64)
    if c.shape != (4,) or not np.all((c >= 0.0) & (c <= 1.0)):
        raise ValueError(f"{name} must be 4 numbers (r, g, b, a) in [0, 1], got {rgba!r}")
    r, g, b, a = c.tolist()
    return ColorRGBA(r=r, g=g, b=b, a=a)


def _marker(ns: str, mid: int, kind: int, xy: np.ndarray, *, stamp_ns: int, frame_id: str,
            z: float, line_width: float, color: ColorRGBA) -> Marker:
    m = Marker(header=header_msg(stamp_ns, frame_id), ns=ns, id=mid, type=kind,
               action=Marker.ADD, color=color)
    m.pose.orientation.w = 1.0  # identity; a zero quaternion is invalid for RViz
    m.scale.x = line_width  # lines use scale.x only
    m.points = [Point(x=x, y=y, z=z) for x, y in xy.tolist()]
    return m


def channel_markers(walls, cell_lines, *, stamp_ns: int, frame_id: str, z: float,
                    line_width: float, wall_color=WALL_COLOR,
                    cell_color=CELL_COLOR) -> MarkerArray:
    """MarkerArray of the channel.

    walls: list of (k, 2) polylines [m], k >= 2; cell_lines: (m, 2, 2) segments [m] (m may be
    0); z: height of the lines [m]; line_width [m]; colours RGBA in [0, 1].
    """
    frame_id = frame(frame_id)
    z = finite("z", z)
    line_width = positive("line_width", line_width)
    wall_c, cell_c = _color("wall_color", wall_color), _color("cell_color", cell_color)
    common = dict(stamp_ns=stamp_ns, frame_id=frame_id, z=z, line_width=line_width)
    markers = []
    for i, wall in enumerate(walls):
        xy = points(f"walls[{i}]", wall)
        if len(xy) < 2:
            raise ValueError(f"walls[{i}] has {len(xy)} points; a polyline needs at least 2")
        markers.append(_marker("walls", i, Marker.LINE_STRIP, xy, color=wall_c, **common))
    segs = np.asarray(cell_lines, dtype=np.float64)
    if segs.size == 0:
        segs = segs.reshape(0, 2, 2)
    if segs.ndim != 3 or segs.shape[1:] != (2, 2):
        raise ValueError(f"cell_lines must have shape (m, 2, 2), got {segs.shape}")
    if len(segs):
        xy = points("cell_lines", segs.reshape(-1, 2))
        markers.append(_marker("cells", 0, Marker.LINE_LIST, xy, color=cell_c, **common))
    return MarkerArray(markers=markers)


def _xy_in_frame(marker: Marker) -> np.ndarray:
    """(k, 2) x, y of a marker's points in the header frame (its pose applied)."""
    pts = np.array([(p.x, p.y, p.z) for p in marker.points], dtype=np.float64).reshape(-1, 3)
    o, t = marker.pose.orientation, marker.pose.position
    q = np.array([o.x, o.y, o.z, o.w])
    if np.any(q != 0.0) and not np.allclose(q, [0.0, 0.0, 0.0, 1.0]):
        pts = Rotation.from_quat(q).apply(pts)
    return pts[:, :2] + np.array([t.x, t.y])


@dataclass(frozen=True)
class MarkerLines:
    """The lines of one ADD marker: its namespace ``ns`` and ``id``, ``polylines`` (x, y) [m] in
    the header frame (a LINE_STRIP gives one (k, 2) array, a LINE_LIST one (2, 2) array per
    segment), ``rgba`` its colour (4 numbers in [0, 1]) and ``width`` [m] its line width
    (scale.x)."""

    ns: str
    id: int
    polylines: list
    rgba: tuple
    width: float


def marker_lines(msg: MarkerArray) -> list[MarkerLines]:
    """The ADD markers of ``msg`` as lines, in message order (any MarkerArray-like object,
    e.g. one decoded from a recording).

    Markers whose action is not ADD are skipped; other marker types than LINE_STRIP and
    LINE_LIST raise ValueError. Each marker's pose is applied (a zero quaternion counts as the
    identity, as RViz does).
    """
    out: list[MarkerLines] = []
    for m in msg.markers:
        if m.action != Marker.ADD:
            continue
        if m.type not in (Marker.LINE_STRIP, Marker.LINE_LIST):
            raise ValueError(f"marker {m.ns!r}/{m.id} has type {m.type}; only LINE_STRIP "
                             f"({Marker.LINE_STRIP}) and LINE_LIST ({Marker.LINE_LIST}) are read")
        xy = _xy_in_frame(m)
        if m.type == Marker.LINE_STRIP:
            lines = [xy]
        else:
            if len(xy) % 2:
                raise ValueError(f"LINE_LIST marker {m.ns!r}/{m.id} has an odd number of "
                                 f"points ({len(xy)})")
            lines = list(xy.reshape(-1, 2, 2))
        c = m.color
        out.append(MarkerLines(ns=m.ns, id=m.id, polylines=lines,
                               rgba=(c.r, c.g, c.b, c.a), width=float(m.scale.x)))
    return out


def marker_polylines(msg: MarkerArray) -> dict[str, list[np.ndarray]]:
    """Namespace -> polylines (x, y) [m] of the ADD markers of ``msg``, in message order (see
    :func:`marker_lines`)."""
    out: dict[str, list[np.ndarray]] = {}
    for m in marker_lines(msg):
        out.setdefault(m.ns, []).extend(m.polylines)
    return out
