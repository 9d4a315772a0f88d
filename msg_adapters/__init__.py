# SPDX-License-Identifier: MIT
"""Pure conversions between engine arrays and ROS 2 messages, both ways.

Knows nothing of the node and nothing of numba: functions from numpy arrays to message objects
and back, usable without a running ROS graph. SI units; stamps are integer nanoseconds.
"""
from .cloud import cloud_arrays, cloud_dtype, particle_cloud
from .diagnostics import LEVELS, Status, diagnostic_array, diagnostic_statuses
from .drift import drift_of, drift_twist
from .markers import MarkerLines, channel_markers, marker_lines, marker_polylines
from .poses import pose_array, pose_array_arrays, pose_array_cdr
from .stamps import clock_msg, clock_nanoseconds, header_msg, nanoseconds, time_msg
from .transforms import static_transform, transforms_of

__all__ = [
    "LEVELS", "MarkerLines", "Status", "channel_markers", "clock_msg", "clock_nanoseconds",
    "cloud_arrays", "cloud_dtype", "diagnostic_array", "diagnostic_statuses", "drift_of",
    "drift_twist", "header_msg",
    "marker_lines", "marker_polylines", "nanoseconds", "particle_cloud", "pose_array",
    "pose_array_arrays", "pose_array_cdr", "static_transform", "time_msg", "transforms_of",
]
