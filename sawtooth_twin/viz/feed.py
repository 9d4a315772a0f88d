# SPDX-License-Identifier: MIT
"""The twin's messages -> the rerun sink: one road for the replay (messages read from an MCAP)
and the live stream (messages as the node publishes them), so both show the same thing.

Messages are named by the interface's topic key (``ros/interface.py`` TOPICS, e.g. "cloud"),
not by topic, so a namespace changes nothing here. Decoding is msg_adapters'.
"""
from __future__ import annotations

from types import SimpleNamespace
from typing import Any

from visualization_msgs.msg import Marker

import msg_adapters as ma

from .sink import LINE_GROUPS, SERIES, RerunSink

SHOWN = ("cloud", "markers", "diagnostics", *SERIES)
"""The topic keys the sink shows; the others (poses, clock) add nothing to the view."""


def line_markers(msg: Any) -> SimpleNamespace:
    """The markers the sink draws: the line strips and lists of its line groups (other
    markers are left alone, whatever their type)."""
    return SimpleNamespace(markers=[m for m in msg.markers if m.ns in LINE_GROUPS
                                    and m.type in (Marker.LINE_STRIP, Marker.LINE_LIST)])


def feed(sink: RerunSink, key: str, msg: Any, t_ns: int) -> bool:
    """Log message ``msg`` of topic key ``key`` (one of SHOWN) at simulated time ``t_ns``
    [ns]; True when it was a sphere frame. A message the decoders refuse raises ValueError,
    a cloud without the fields the sink needs KeyError."""
    if key == "cloud":
        sink.spheres(t_ns, ma.cloud_arrays(msg))
        return True
    if key == "markers":
        sink.lines(ma.marker_lines(line_markers(msg)))
    elif key in SERIES:
        sink.scalar(SERIES[key], t_ns, msg.data)
    elif key == "diagnostics":
        sink.diagnostics(t_ns, ma.diagnostic_statuses(msg))
    else:
        raise ValueError(f"topic key {key!r} is not shown; allowed: {', '.join(SHOWN)}")
    return False
