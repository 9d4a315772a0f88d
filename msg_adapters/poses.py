# SPDX-License-Identifier: MIT
"""Sphere positions and spin angles <-> geometry_msgs/PoseArray.

The engine integrates the two horizontal spin components into angles (theta_x, theta_y) [rad];
a sphere's orientation is published as the rotation whose rotation vector is
(theta_x, theta_y, 0). (Finite rotations about x and y do not commute, so this is a chosen
mapping, exact for the rolling direction of each axis alone.)
"""
from __future__ import annotations

import struct

import numpy as np
from geometry_msgs.msg import Pose, PoseArray
from scipy.spatial.transform import Rotation

from ._checks import finite, frame, points
from .stamps import header_msg, nanoseconds, time_msg


def _poses(positions, rotation_vectors, z) -> tuple[np.ndarray, np.ndarray, float]:
    """Checked positions (n, 2), quaternions (n, 4) as (x, y, z, w), z."""
    pos = points("positions", positions)
    n = len(pos)
    rot = points("rotation_vectors", rotation_vectors, n=n, columns=(2, 3))
    z = finite("z", z)
    rotvec = np.zeros((n, 3))
    rotvec[:, :rot.shape[1]] = rot
    quat = Rotation.from_rotvec(rotvec).as_quat() if n else np.zeros((0, 4))
    return pos, quat, z


def pose_array(positions, rotation_vectors, *, stamp_ns: int, frame_id: str,
               z: float) -> PoseArray:
    """PoseArray of n spheres.

    positions: (n, 2) centres [m]; rotation_vectors: (n, 2) or (n, 3) [rad] (a third column, if
    given, is the spin angle about z); z: height of the centres [m] (the sphere radius for
    spheres resting on the plate); stamp_ns: header stamp [ns]; frame_id: header frame.
    """
    pos, quat, z = _poses(positions, rotation_vectors, z)
    msg = PoseArray(header=header_msg(stamp_ns, frame(frame_id)))
    if len(pos) == 0:
        return msg
    poses = []
    # Pose() then attribute sets: Pose(position=Point(...)) would build each default twice.
    for (px, py), (qx, qy, qz, qw) in zip(pos.tolist(), quat.tolist()):
        pose = Pose()
        p, q = pose.position, pose.orientation
        p.x, p.y, p.z = px, py, z
        q.x, q.y, q.z, q.w = qx, qy, qz, qw
        poses.append(pose)
    msg.poses = poses
    return msg


def pose_array_cdr(positions, rotation_vectors, *, stamp_ns: int, frame_id: str,
                   z: float) -> bytes:
    """The same PoseArray as :func:`pose_array`, already serialised: the bytes
    ``rclpy.serialization.serialize_message(pose_array(...))`` gives (CDR, little endian; same
    layout and length, padding zeroed here where rclpy leaves whatever was in memory), built by
    numpy in tens of microseconds instead of milliseconds (rclpy builds and converts one Python
    object per pose). Publish it with ``publisher.publish(data)``, record it with
    ``McapRecorder.write_serialized``.

    Layout (XCDR1, alignment counted from the end of the 4-byte encapsulation header):
    int32 sec, uint32 nanosec, uint32 length + frame_id + NUL, pad to 4, uint32 n,
    pad to 8, n x 7 float64 (position x, y, z, orientation x, y, z, w).
    """
    pos, quat, z = _poses(positions, rotation_vectors, z)
    stamp = time_msg(stamp_ns)
    frame_bytes = frame(frame_id).encode("utf-8") + b"\0"
    out = bytearray(b"\x00\x01\x00\x00")  # CDR_LE encapsulation
    out += struct.pack("<iII", stamp.sec, stamp.nanosec, len(frame_bytes)) + frame_bytes
    out += bytes(-(len(out) - 4) % 4)
    out += struct.pack("<I", len(pos))
    if len(pos):
        out += bytes(-(len(out) - 4) % 8)
        rows = np.empty((len(pos), 7), dtype="<f8")
        rows[:, :2], rows[:, 2], rows[:, 3:] = pos, z, quat
        out += rows.tobytes()
    return bytes(out)


def pose_array_arrays(msg: PoseArray) -> tuple[np.ndarray, np.ndarray, int]:
    """(positions (n, 2) [m], rotation_vectors (n, 3) [rad], stamp [ns]) of a PoseArray.

    The rotation vectors come back as scipy gives them, with angle in [0, pi]: a vector longer
    than pi returns as the equivalent rotation, not the same numbers. The z of the positions is
    dropped. A zero quaternion (an unset orientation) raises ValueError.
    """
    n = len(msg.poses)
    pos = np.empty((n, 2))
    quat = np.empty((n, 4))
    for i, pose in enumerate(msg.poses):
        p, q = pose.position, pose.orientation
        pos[i] = p.x, p.y
        quat[i] = q.x, q.y, q.z, q.w
    if n == 0:
        return pos, np.zeros((0, 3)), nanoseconds(msg.header.stamp)
    norms = np.linalg.norm(quat, axis=1)
    if np.any(norms == 0.0):
        raise ValueError(f"pose {int(np.argmin(norms))} has a zero quaternion (no orientation)")
    rotvec = Rotation.from_quat(quat).as_rotvec()
    return pos, rotvec, nanoseconds(msg.header.stamp)
