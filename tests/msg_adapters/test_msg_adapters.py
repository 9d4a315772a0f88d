# SPDX-License-Identifier: MIT
"""msg_adapters without a ROS graph: round trips both ways, and checks against facts stated
apart from the adapters (rclpy's own Time, the quaternion of a rotation written out by hand,
the sensor_msgs/PointCloud2 layout rules unpacked with struct, CDR round trips through
rclpy.serialization)."""
from __future__ import annotations

import array
import math
import struct

import numpy as np
import pytest
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseArray, TwistStamped
from rclpy.serialization import deserialize_message, serialize_message
from rclpy.time import Time as RclpyTime
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2, PointField
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

import msg_adapters as ma


def cdr_round_trip(msg):
    """The message after CDR serialisation and back (what a subscriber or a bag sees)."""
    return deserialize_message(serialize_message(msg), type(msg))


# --- stamps ---------------------------------------------------------------------------------

STAMPS = [0, 1, 999_999_999, 1_000_000_000, 1_000_000_001, 12_345_678_901_234,
          (2 ** 31 - 1) * 1_000_000_000 + 999_999_999]


@pytest.mark.parametrize("ns", STAMPS)
def test_time_matches_rclpy_and_round_trips(ns):
    msg = ma.time_msg(ns)
    ref = RclpyTime(nanoseconds=ns).to_msg()
    assert (msg.sec, msg.nanosec) == (ref.sec, ref.nanosec)
    assert ma.nanoseconds(msg) == ns
    assert ma.nanoseconds(cdr_round_trip(msg)) == ns
    assert ma.nanoseconds(Time(sec=ref.sec, nanosec=ref.nanosec)) == ns


@pytest.mark.parametrize("ns", STAMPS)
def test_clock_round_trips(ns):
    msg = ma.clock_msg(ns)
    assert isinstance(msg, Clock)
    assert ma.clock_nanoseconds(cdr_round_trip(msg)) == ns


def test_numpy_integer_stamps_are_exact():
    ns = np.int64(7_000_000_123)
    assert ma.nanoseconds(ma.time_msg(ns)) == 7_000_000_123


@pytest.mark.parametrize("bad, error", [(1.5, TypeError), (1e9, TypeError), (True, TypeError),
                                        ("5", TypeError), (-1, ValueError),
                                        (2 ** 31 * 10 ** 9, ValueError)])
def test_bad_stamps_are_refused(bad, error):
    with pytest.raises(error, match="nanoseconds"):
        ma.time_msg(bad)


# --- poses ----------------------------------------------------------------------------------

def hand_quaternion(rotvec):
    """(x, y, z, w) of a rotation vector, written out: axis sin(theta/2), cos(theta/2)."""
    theta = math.sqrt(sum(c * c for c in rotvec))
    if theta == 0.0:
        return (0.0, 0.0, 0.0, 1.0)
    s = math.sin(theta / 2) / theta
    return (rotvec[0] * s, rotvec[1] * s, rotvec[2] * s, math.cos(theta / 2))


def quats(msg):
    return np.array([(p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w)
                     for p in msg.poses])


def test_quaternion_of_known_rotations():
    rot = np.array([[math.pi / 2, 0.0], [0.0, math.pi / 2], [0.0, 0.0], [math.pi, 0.0]])
    msg = ma.pose_array(np.zeros((4, 2)), rot, stamp_ns=0, frame_id="world", z=0.0)
    h = math.sqrt(0.5)
    expected = np.array([[h, 0, 0, h], [0, h, 0, h], [0, 0, 0, 1], [1, 0, 0, 0]])
    np.testing.assert_allclose(quats(msg), expected, atol=1e-15)


def test_quaternion_rotates_like_the_rotation_vector(rng):
    """A sphere rolled by theta_x about x carries +y to cos y + sin z (right-hand rule)."""
    theta = 0.7
    q = quats(ma.pose_array(np.zeros((1, 2)), [[theta, 0.0]], stamp_ns=0, frame_id="w",
                            z=0.0))[0]
    x, y, z, w = q
    # v' = v + 2w (u x v) + 2 u x (u x v), u = (x, y, z), v = e_y
    u = np.array([x, y, z])
    v = np.array([0.0, 1.0, 0.0])
    uv = np.cross(u, v)
    rotated = v + 2 * w * uv + 2 * np.cross(u, uv)
    np.testing.assert_allclose(rotated, [0.0, math.cos(theta), math.sin(theta)], atol=1e-15)


def test_pose_array_fields_and_round_trip(rng):
    n = 200
    pos = rng.uniform(-0.5, 0.5, (n, 2))
    rot = rng.uniform(-1.0, 1.0, (n, 2))  # |theta| < pi: the rotation vector itself comes back
    msg = ma.pose_array(pos, rot, stamp_ns=3_000_000_007, frame_id="channel", z=0.006)
    assert msg.header.frame_id == "channel"
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (3, 7)
    assert len(msg.poses) == n
    for p, (px, py), r in zip(msg.poses, pos, rot):
        assert (p.position.x, p.position.y, p.position.z) == (px, py, 0.006)
        np.testing.assert_allclose((p.orientation.x, p.orientation.y, p.orientation.z,
                                    p.orientation.w), hand_quaternion((*r, 0.0)), atol=1e-15)
    for m in (msg, cdr_round_trip(msg)):
        back_pos, back_rot, stamp = ma.pose_array_arrays(m)
        np.testing.assert_array_equal(back_pos, pos)
        np.testing.assert_allclose(back_rot, np.c_[rot, np.zeros(n)], atol=1e-12)
        assert stamp == 3_000_000_007


@pytest.mark.parametrize("frame_id", ["w", "ab", "abc", "abcd", "channel", "\u00e9"])
@pytest.mark.parametrize("n", [0, 1, 2, 126])
def test_pose_array_cdr_is_what_rclpy_serialises(rng, frame_id, n):
    """Same length as rclpy's serialisation, and rclpy (Fast CDR) reads it back as the very
    PoseArray that pose_array builds (a misplaced alignment would shift every field)."""
    pos, rot = rng.uniform(-1, 1, (n, 2)), rng.uniform(-3, 3, (n, 2))
    kw = dict(stamp_ns=123_456_789_012, frame_id=frame_id, z=0.006)
    ours = ma.pose_array_cdr(pos, rot, **kw)
    reference = ma.pose_array(pos, rot, **kw)
    theirs = serialize_message(reference)
    assert len(ours) == len(theirs) and ours[:4] == theirs[:4]
    back = deserialize_message(ours, PoseArray)
    assert back.header.frame_id == frame_id
    assert ma.nanoseconds(back.header.stamp) == 123_456_789_012
    assert len(back.poses) == n
    for a, b in zip(back.poses, reference.poses):
        assert (a.position.x, a.position.y, a.position.z) == \
            (b.position.x, b.position.y, b.position.z)
        assert (a.orientation.x, a.orientation.y, a.orientation.z, a.orientation.w) == \
            (b.orientation.x, b.orientation.y, b.orientation.z, b.orientation.w)


def test_three_column_rotation_vectors_and_long_ones(rng):
    rot = rng.uniform(-3 * math.pi, 3 * math.pi, (50, 3))  # beyond pi: equivalent rotation
    msg = ma.pose_array(np.zeros((50, 2)), rot, stamp_ns=0, frame_id="w", z=0.0)
    _, back, _ = ma.pose_array_arrays(msg)
    assert np.all(np.linalg.norm(back, axis=1) <= math.pi + 1e-12)
    for r, b in zip(rot, back):  # same rotation: quaternions equal up to sign
        qa, qb = np.array(hand_quaternion(r)), np.array(hand_quaternion(b))
        assert min(np.abs(qa - qb).max(), np.abs(qa + qb).max()) < 1e-12


def test_empty_pose_array():
    msg = ma.pose_array(np.zeros((0, 2)), np.zeros((0, 2)), stamp_ns=5, frame_id="w", z=0.0)
    pos, rot, stamp = ma.pose_array_arrays(cdr_round_trip(msg))
    assert pos.shape == (0, 2) and rot.shape == (0, 3) and stamp == 5


@pytest.mark.parametrize("pos, rot, match", [
    (np.zeros((3, 3)), np.zeros((3, 2)), "positions must have shape"),
    (np.zeros((3, 2)), np.zeros((3, 4)), "rotation_vectors must have shape"),
    (np.zeros((3, 2)), np.zeros((2, 2)), "rotation_vectors has 2 rows"),
    (np.array([[0.0, np.nan]]), np.zeros((1, 2)), "positions must be finite"),
])
def test_bad_poses_are_refused(pos, rot, match):
    with pytest.raises(ValueError, match=match):
        ma.pose_array(pos, rot, stamp_ns=0, frame_id="w", z=0.0)


def test_bad_frame_and_z_are_refused():
    with pytest.raises(ValueError, match="frame_id"):
        ma.pose_array(np.zeros((1, 2)), np.zeros((1, 2)), stamp_ns=0, frame_id="", z=0.0)
    with pytest.raises(ValueError, match="z must be finite"):
        ma.pose_array(np.zeros((1, 2)), np.zeros((1, 2)), stamp_ns=0, frame_id="w", z=math.inf)


def test_zero_quaternion_is_refused_on_read():
    msg = PoseArray()
    msg.poses = ma.pose_array(np.zeros((1, 2)), np.zeros((1, 2)), stamp_ns=0, frame_id="w",
                              z=0.0).poses
    msg.poses[0].orientation.w = 0.0
    with pytest.raises(ValueError, match="zero quaternion"):
        ma.pose_array_arrays(msg)


# --- point cloud ----------------------------------------------------------------------------

def cloud_inputs(rng, n=126):
    pos = rng.uniform(-0.3, 0.3, (n, 2))
    vel = rng.normal(0.0, 0.1, (n, 2))
    ids = rng.permutation(n)
    tracers = rng.random(n) < 0.2
    return pos, vel, ids, tracers


def test_cloud_layout_follows_the_pointcloud2_spec(rng):
    pos, vel, ids, tracers = cloud_inputs(rng)
    msg = ma.particle_cloud(pos, vel, ids, tracers, z=0.006, stamp_ns=42, frame_id="channel")
    sizes = {PointField.FLOAT32: 4, PointField.UINT32: 4, PointField.UINT8: 1}
    expected = {"x": PointField.FLOAT32, "y": PointField.FLOAT32, "z": PointField.FLOAT32,
                "vx": PointField.FLOAT32, "vy": PointField.FLOAT32, "id": PointField.UINT32,
                "tracer": PointField.UINT8}
    assert {f.name: f.datatype for f in msg.fields} == expected
    assert all(f.count == 1 for f in msg.fields)
    spans = sorted((f.offset, f.offset + sizes[f.datatype]) for f in msg.fields)
    assert all(a[1] <= b[0] for a, b in zip(spans, spans[1:])), "fields overlap"
    assert spans[-1][1] <= msg.point_step
    assert all(f.offset % sizes[f.datatype] == 0 for f in msg.fields), "unaligned field"
    assert msg.height == 1 and msg.width == len(pos)
    assert msg.row_step == msg.point_step * msg.width
    assert len(msg.data) == msg.row_step * msg.height
    assert msg.is_dense is True and msg.is_bigendian is False
    assert msg.header.frame_id == "channel" and ma.nanoseconds(msg.header.stamp) == 42


def test_cloud_bytes_unpack_with_struct(rng):
    """The bytes, read with struct at the offsets the fields declare, hold the inputs."""
    pos, vel, ids, tracers = cloud_inputs(rng, 20)
    msg = ma.particle_cloud(pos, vel, ids, tracers, z=0.006, stamp_ns=0, frame_id="w")
    data = bytes(msg.data)
    off = {f.name: f.offset for f in msg.fields}
    for i in range(len(pos)):
        base = i * msg.point_step
        f32 = {k: struct.unpack_from("<f", data, base + off[k])[0]
               for k in ("x", "y", "z", "vx", "vy")}
        assert f32["x"] == np.float32(pos[i, 0]) and f32["y"] == np.float32(pos[i, 1])
        assert f32["z"] == np.float32(0.006)
        assert f32["vx"] == np.float32(vel[i, 0]) and f32["vy"] == np.float32(vel[i, 1])
        assert struct.unpack_from("<I", data, base + off["id"])[0] == ids[i]
        assert struct.unpack_from("<B", data, base + off["tracer"])[0] == int(tracers[i])


def test_cloud_round_trip(rng):
    pos, vel, ids, tracers = cloud_inputs(rng)
    msg = ma.particle_cloud(pos, vel, ids, tracers, z=0.006, stamp_ns=0, frame_id="w")
    for m in (msg, cdr_round_trip(msg)):
        out = ma.cloud_arrays(m)
        assert set(out) == {"x", "y", "z", "vx", "vy", "id", "tracer"}
        np.testing.assert_array_equal(out["x"], pos[:, 0].astype(np.float32))
        np.testing.assert_array_equal(out["y"], pos[:, 1].astype(np.float32))
        np.testing.assert_array_equal(out["vx"], vel[:, 0].astype(np.float32))
        np.testing.assert_array_equal(out["vy"], vel[:, 1].astype(np.float32))
        np.testing.assert_array_equal(out["z"], np.full(len(pos), np.float32(0.006)))
        np.testing.assert_array_equal(out["id"], ids)
        np.testing.assert_array_equal(out["tracer"].astype(bool), tracers)


def test_cloud_arrays_reads_a_foreign_layout():
    """A big-endian organised cloud with float64, a count-3 field and row padding, packed by
    hand with struct."""
    h, w, step, pad = 2, 3, 8 + 3 * 2 + 1 + 1, 4  # f64 t; 3 x i16 rgb; u8 flag; 1 byte gap
    fields = [PointField(name="flag", offset=14, datatype=PointField.UINT8, count=1),
              PointField(name="t", offset=0, datatype=PointField.FLOAT64, count=1),
              PointField(name="rgb", offset=8, datatype=PointField.INT16, count=3)]
    rows = []
    for r in range(h):
        row = b"".join(struct.pack(">dhhhBx", 0.5 * (r * w + c), -c, c, r, r * w + c)
                       for c in range(w))
        rows.append(row + b"\xff" * pad)
    msg = PointCloud2(height=h, width=w, fields=fields, is_bigendian=True, point_step=step,
                      row_step=w * step + pad, data=array.array("B", b"".join(rows)),
                      is_dense=True)
    out = ma.cloud_arrays(cdr_round_trip(msg))
    k = np.arange(h * w)
    np.testing.assert_array_equal(out["t"], 0.5 * k)
    np.testing.assert_array_equal(out["flag"], k)
    np.testing.assert_array_equal(out["rgb"], np.c_[-(k % w), k % w, k // w])
    assert out["t"].dtype == np.float64 and out["rgb"].shape == (h * w, 3)
    assert out["t"].dtype.isnative


def test_cloud_floats_overflowing_float32_are_not_dense():
    msg = ma.particle_cloud([[1e39, 0.0]], [[0.0, 0.0]], [0], [False], z=0.0, stamp_ns=0,
                            frame_id="w")
    assert msg.is_dense is False


def test_empty_cloud():
    msg = ma.particle_cloud(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0, int),
                            np.zeros(0, bool), z=0.0, stamp_ns=0, frame_id="w")
    out = ma.cloud_arrays(cdr_round_trip(msg))
    assert msg.width == 0 and len(msg.data) == 0 and all(len(v) == 0 for v in out.values())


@pytest.mark.parametrize("ids, tracers, match", [
    ([0, -1], [True, False], r"ids must be in \[0, 2\^32\)"),
    ([0.0, 1.0], [True, False], "ids must be an integer array"),
    ([0, 1], [1, 0], "tracers must be a bool array"),
    ([0, 1, 2], [True, False], r"ids must be an integer array of shape \(2,\)"),
])
def test_bad_cloud_inputs_are_refused(ids, tracers, match):
    with pytest.raises(ValueError, match=match):
        ma.particle_cloud(np.zeros((2, 2)), np.zeros((2, 2)), np.array(ids), np.array(tracers),
                          z=0.0, stamp_ns=0, frame_id="w")


def test_bad_foreign_clouds_are_refused():
    msg = PointCloud2(height=1, width=2, point_step=4, row_step=8,
                      fields=[PointField(name="x", offset=0, datatype=99, count=1)],
                      data=array.array("B", bytes(8)))
    with pytest.raises(ValueError, match="datatype 99"):
        ma.cloud_arrays(msg)
    msg.fields = [PointField(name="x", offset=2, datatype=PointField.FLOAT32, count=1)]
    with pytest.raises(ValueError, match="runs past point_step"):
        ma.cloud_arrays(msg)
    msg.fields = [PointField(name="x", offset=0, datatype=PointField.FLOAT32, count=1)]
    msg.data = array.array("B", bytes(7))
    with pytest.raises(ValueError, match="needs 8"):
        ma.cloud_arrays(msg)


# --- markers --------------------------------------------------------------------------------

def channel(rng):
    walls = [np.c_[np.full(7, -0.01), np.linspace(0, 0.3, 7)],
             np.c_[0.01 + 0.005 * (np.arange(9) % 2), np.linspace(0, 0.3, 9)]]
    cells = np.stack([np.c_[[-0.01, 0.01], [y, y]] for y in (0.0, 0.1, 0.2)])
    return walls, cells


def test_channel_markers_structure(rng):
    walls, cells = channel(rng)
    msg = ma.channel_markers(walls, cells, stamp_ns=9, frame_id="channel", z=0.001,
                             line_width=0.0005)
    by_ns = {}
    for m in msg.markers:
        by_ns.setdefault(m.ns, []).append(m)
    assert [m.type for m in by_ns["walls"]] == [Marker.LINE_STRIP] * 2
    assert [m.type for m in by_ns["cells"]] == [Marker.LINE_LIST]
    for ms in by_ns.values():
        assert len({m.id for m in ms}) == len(ms), "ids must be unique per namespace"
    for m in msg.markers:
        assert m.action == Marker.ADD
        assert m.header.frame_id == "channel" and ma.nanoseconds(m.header.stamp) == 9
        assert m.scale.x == 0.0005 and m.color.a > 0.0
        o = m.pose.orientation
        assert (o.x, o.y, o.z, o.w) == (0.0, 0.0, 0.0, 1.0)
        assert all(p.z == 0.001 for p in m.points)
    assert len(by_ns["cells"][0].points) == 2 * len(cells)


def test_channel_markers_round_trip(rng):
    walls, cells = channel(rng)
    msg = ma.channel_markers(walls, cells, stamp_ns=0, frame_id="w", z=0.0, line_width=0.001)
    for m in (msg, cdr_round_trip(msg)):
        out = ma.marker_polylines(m)
        assert set(out) == {"walls", "cells"}
        assert len(out["walls"]) == len(walls)
        for a, b in zip(out["walls"], walls):
            np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(np.stack(out["cells"]), cells)


def test_no_cells_no_cell_marker(rng):
    walls, _ = channel(rng)
    msg = ma.channel_markers(walls, np.zeros((0, 2, 2)), stamp_ns=0, frame_id="w", z=0.0,
                             line_width=0.001)
    assert set(ma.marker_polylines(msg)) == {"walls"}


def test_marker_polylines_applies_a_foreign_pose():
    """A LINE_STRIP posed 90 degrees about z and shifted by (1, 2): (1, 0) lands on (1, 3)."""
    m = Marker(ns="x", id=0, type=Marker.LINE_STRIP, action=Marker.ADD)
    m.pose.position.x, m.pose.position.y = 1.0, 2.0
    m.pose.orientation.z = m.pose.orientation.w = math.sqrt(0.5)
    m.points = ma.channel_markers([[[0.0, 0.0], [1.0, 0.0]]], np.zeros((0, 2, 2)),
                                  stamp_ns=0, frame_id="w", z=0.0,
                                  line_width=1.0).markers[0].points
    deleted = Marker(ns="gone", id=0, type=Marker.LINE_STRIP, action=Marker.DELETE)
    out = ma.marker_polylines(MarkerArray(markers=[m, deleted]))
    assert set(out) == {"x"}
    np.testing.assert_allclose(out["x"][0], [[1.0, 2.0], [1.0, 3.0]], atol=1e-15)


def test_bad_markers_are_refused(rng):
    walls, cells = channel(rng)
    kw = dict(stamp_ns=0, frame_id="w", z=0.0)
    with pytest.raises(ValueError, match="at least 2"):
        ma.channel_markers([[[0.0, 0.0]]], cells, line_width=0.001, **kw)
    with pytest.raises(ValueError, match=r"cell_lines must have shape \(m, 2, 2\)"):
        ma.channel_markers(walls, np.zeros((3, 2)), line_width=0.001, **kw)
    with pytest.raises(ValueError, match="line_width must be > 0"):
        ma.channel_markers(walls, cells, line_width=0.0, **kw)
    with pytest.raises(ValueError, match="wall_color"):
        ma.channel_markers(walls, cells, line_width=0.001, wall_color=(2, 0, 0, 1), **kw)
    with pytest.raises(ValueError, match="only LINE_STRIP"):
        ma.marker_polylines(MarkerArray(markers=[Marker(type=Marker.SPHERE)]))


# --- diagnostics ----------------------------------------------------------------------------

def test_diagnostics_round_trip_and_level_bytes():
    statuses = [
        ma.Status("sawtooth_twin: simulation", "OK", "running", "engine",
                  {"real_time_factor": 1.93, "spheres": 126, "method": "gear5"}),
        ma.Status("sawtooth_twin: recorder", "WARN", "slow disk"),
        ma.Status("x", "ERROR", "unstable", values={"time": 0.1 + 0.2}),
        ma.Status("y", "STALE", ""),
    ]
    msg = ma.diagnostic_array(statuses, stamp_ns=1_500_000_000)
    assert isinstance(msg, DiagnosticArray)
    # diagnostic_msgs/DiagnosticStatus: OK=0, WARN=1, ERROR=2, STALE=3 (a byte)
    assert [s.level for s in msg.status] == [bytes([0]), bytes([1]), bytes([2]), bytes([3])]
    assert ma.nanoseconds(msg.header.stamp) == 1_500_000_000
    for m in (msg, cdr_round_trip(msg)):
        back = ma.diagnostic_statuses(m)
        assert [(s.name, s.level, s.message, s.hardware_id) for s in back] == \
            [(s.name, s.level, s.message, s.hardware_id) for s in statuses]
        assert back[0].values == {"real_time_factor": "1.93", "spheres": "126",
                                  "method": "gear5"}
        assert float(back[2].values["time"]) == 0.1 + 0.2  # floats read back exactly


def test_unknown_levels_are_refused():
    with pytest.raises(ValueError, match="OK, WARN, ERROR, STALE"):
        ma.Status("a", "FATAL", "")
    with pytest.raises(TypeError, match="values"):
        ma.Status("a", "OK", "", values={"k": [1, 2]})
    msg = DiagnosticArray(status=[DiagnosticStatus(level=bytes([9]), name="a")])
    with pytest.raises(ValueError, match="level"):
        ma.diagnostic_statuses(msg)


def test_status_is_frozen_and_keeps_its_own_values():
    values = {"a": 1}
    s = ma.Status("n", "OK", "", values=values)
    values["a"] = 2
    assert s.values == {"a": 1}
    with pytest.raises(AttributeError):
        s.level = "WARN"


# ----------------------------------------------------------------------------- drift, tf
def test_stamped_drift_round_trips_through_rclpy():
    msg = ma.drift_twist(-0.0123, stamp_ns=3_033_330_000, frame_id="rig1/channel")
    back = deserialize_message(serialize_message(msg), TwistStamped)
    assert ma.drift_of(back) == (3_033_330_000, -0.0123)
    assert back.header.frame_id == "rig1/channel"
    assert (back.twist.linear.x, back.twist.linear.z) == (0.0, 0.0)
    with pytest.raises(ValueError, match="drift must be finite"):
        ma.drift_twist(math.nan, stamp_ns=0, frame_id="channel")


def test_static_transform_is_the_identity_between_two_frames():
    msg = ma.static_transform("world", "rig2/channel", stamp_ns=5)
    back = deserialize_message(serialize_message(msg), TFMessage)
    assert ma.transforms_of(back) == [("world", "rig2/channel", 5,
                                       (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0))]
    with pytest.raises(ValueError, match="two frames"):
        ma.static_transform("channel", "channel", stamp_ns=0)
    with pytest.raises(ValueError, match="non-empty"):
        ma.static_transform("", "channel", stamp_ns=0)
