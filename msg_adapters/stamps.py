# SPDX-License-Identifier: MIT
"""Simulated time as integer nanoseconds <-> builtin_interfaces/Time, rosgraph_msgs/Clock, and the
std_msgs/Header that carries a stamp.

Integer nanoseconds keep simulated stamps exact (a float of seconds loses nanoseconds after
about 100 days and rounds 1e-5 s steps).
"""
from __future__ import annotations

from builtin_interfaces.msg import Time
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Header

from ._checks import integer

NS_PER_S = 1_000_000_000
# Time.sec is int32; ROS time is never negative (rclpy.time.Time refuses it).
MAX_NS = (2 ** 31) * NS_PER_S - 1


def time_msg(nanoseconds: int) -> Time:
    """builtin_interfaces/Time of ``nanoseconds`` [ns] since the clock's epoch, exactly.

    Raises TypeError for a non-integer, ValueError outside [0, 2^31 s).
    """
    ns = integer("nanoseconds", nanoseconds)
    if not 0 <= ns <= MAX_NS:
        raise ValueError(f"nanoseconds must be in [0, {MAX_NS}] (Time.sec is int32 and ROS time "
                         f"is not negative), got {ns}")
    sec, nanosec = divmod(ns, NS_PER_S)
    return Time(sec=sec, nanosec=nanosec)


def nanoseconds(msg: Time) -> int:
    """Integer nanoseconds of a builtin_interfaces/Time."""
    return int(msg.sec) * NS_PER_S + int(msg.nanosec)


def clock_msg(nanoseconds: int) -> Clock:
    """rosgraph_msgs/Clock (what /clock carries under use_sim_time) at ``nanoseconds`` [ns]."""
    return Clock(clock=time_msg(nanoseconds))


def clock_nanoseconds(msg: Clock) -> int:
    """Integer nanoseconds of a rosgraph_msgs/Clock."""
    return nanoseconds(msg.clock)


def header_msg(stamp_ns: int, frame_id: str) -> Header:
    """std_msgs/Header stamped at ``stamp_ns`` [ns] in ``frame_id``."""
    return Header(stamp=time_msg(stamp_ns), frame_id=frame_id)
