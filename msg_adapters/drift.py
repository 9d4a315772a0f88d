# SPDX-License-Identifier: MIT
"""The drift speed as a stamped message: geometry_msgs/TwistStamped in the channel frame,
``twist.linear.y`` = the drift speed [m/s] (the spheres' mean v_y over the drift window; y runs
along the channel). The other components are not measured and stay 0. Beside the plain
std_msgs/Float64 ``drift_speed``, so that plots (Foxglove, PlotJuggler) put it on the
simulated time of its header."""
from __future__ import annotations

from geometry_msgs.msg import TwistStamped

from ._checks import finite, frame
from .stamps import header_msg, nanoseconds


def drift_twist(drift: float, *, stamp_ns: int, frame_id: str) -> TwistStamped:
    """TwistStamped with ``twist.linear.y`` = ``drift`` [m/s] (finite), stamped ``stamp_ns``
    [ns] in ``frame_id``."""
    msg = TwistStamped(header=header_msg(stamp_ns, frame(frame_id)))
    msg.twist.linear.y = finite("drift", drift)
    return msg


def drift_of(msg: TwistStamped) -> tuple[int, float]:
    """(stamp [ns], drift speed [m/s]) of a drift TwistStamped."""
    return nanoseconds(msg.header.stamp), float(msg.twist.linear.y)
