# SPDX-License-Identifier: MIT
"""The twin's frames for tf2: a static transform from a fixed frame (e.g. ``world``) to the
channel frame, as tf2_msgs/TFMessage on ``/tf_static``. The channel frame's origin and axes
are the fixed frame's (identity): a rig placed elsewhere adds its own transform above it."""
from __future__ import annotations

from geometry_msgs.msg import TransformStamped
from tf2_msgs.msg import TFMessage

from ._checks import frame
from .stamps import header_msg, nanoseconds


def static_transform(parent: str, child: str, *, stamp_ns: int) -> TFMessage:
    """TFMessage with one identity transform ``parent`` -> ``child`` stamped ``stamp_ns``
    [ns] (frames non-empty and different)."""
    if frame(parent) == frame(child):
        raise ValueError(f"a transform needs two frames; got {parent!r} for both")
    t = TransformStamped(header=header_msg(stamp_ns, parent), child_frame_id=child)
    t.transform.rotation.w = 1.0
    return TFMessage(transforms=[t])


def transforms_of(msg: TFMessage) -> list[tuple[str, str, int, tuple[float, ...]]]:
    """(parent, child, stamp [ns], (x, y, z [m], qx, qy, qz, qw)) of each transform."""
    out = []
    for t in msg.transforms:
        tr, q = t.transform.translation, t.transform.rotation
        out.append((t.header.frame_id, t.child_frame_id, nanoseconds(t.header.stamp),
                    (tr.x, tr.y, tr.z, q.x, q.y, q.z, q.w)))
    return out
