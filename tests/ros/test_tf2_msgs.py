# SPDX-License-Identifier: MIT
"""tf2_msgs, built from vendor/tf2_msgs into the venv by tools/build_interfaces.py (make venv):
its definition and type hash are upstream's, a TFMessage crosses a real ROS 2 graph to a
late-joining transient-local reader (tf2's /tf_static QoS), and its CDR bytes are those of an
independent serializer, rosbags, working from its own copy of the Jazzy definitions."""
from __future__ import annotations

import time

import pytest
import rclpy
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Quaternion, Transform, TransformStamped, Vector3
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.typesys import Stores, get_typestore
from std_msgs.msg import Header
from tf2_msgs.msg import TFMessage

from tests.support import ROOT

TYPE = "tf2_msgs/msg/TFMessage"
# The hash Jazzy's own tf2_msgs announces (static_transform_publisher's /tf_static endpoint on
# a Jazzy graph, as recorded in public captures); rosbags' is computed independently below.
JAZZY_HASH = "RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087"
# tf2_ros' StaticBroadcasterQoS: the last set of static transforms, kept for late joiners
STATIC = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                    durability=DurabilityPolicy.TRANSIENT_LOCAL,
                    reliability=ReliabilityPolicy.RELIABLE)

# Two transforms as plain values: (sec, nanosec, frame_id, child_frame_id, xyz, xyzw). The
# names' lengths put every field on its alignment, so the CDR stream has no padding bytes
# (fastcdr leaves those uninitialised) and can be compared byte for byte; checked below.
TRANSFORMS = [
    (1_700_000_000, 250_000_000, "map", "channel", (0.125, -0.5, 0.03),
     (0.0, 0.0, 0.6, 0.8)),
    (1_700_000_001, 999_999_999, "map", "cam", (-1.5, 2.25, 1.0e-3),
     (0.5, -0.5, 0.5, 0.5)),
]


@pytest.fixture(scope="module")
def typestore():
    return get_typestore(Stores.ROS2_JAZZY)


def rclpy_message(transforms) -> TFMessage:
    return TFMessage(transforms=[
        TransformStamped(header=Header(stamp=Time(sec=s, nanosec=ns), frame_id=parent),
                         child_frame_id=child,
                         transform=Transform(translation=Vector3(x=t[0], y=t[1], z=t[2]),
                                             rotation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3])))
        for s, ns, parent, child, t, q in transforms])


def rosbags_message(ts, transforms):
    T = ts.types
    return T[TYPE](transforms=[
        T["geometry_msgs/msg/TransformStamped"](
            header=T["std_msgs/msg/Header"](
                stamp=T["builtin_interfaces/msg/Time"](sec=s, nanosec=ns), frame_id=parent),
            child_frame_id=child,
            transform=T["geometry_msgs/msg/Transform"](
                translation=T["geometry_msgs/msg/Vector3"](x=t[0], y=t[1], z=t[2]),
                rotation=T["geometry_msgs/msg/Quaternion"](x=q[0], y=q[1], z=q[2], w=q[3])))
        for s, ns, parent, child, t, q in transforms])


def values(msg) -> list[tuple]:
    """The plain values of a TFMessage (rclpy's or rosbags'), in TRANSFORMS' shape."""
    return [(m.header.stamp.sec, m.header.stamp.nanosec, m.header.frame_id, m.child_frame_id,
             (m.transform.translation.x, m.transform.translation.y, m.transform.translation.z),
             (m.transform.rotation.x, m.transform.rotation.y, m.transform.rotation.z,
              m.transform.rotation.w)) for m in msg.transforms]


def test_the_vendored_definition_is_the_one_rosbags_carries(typestore):
    vendored = (ROOT / "vendor/tf2_msgs/msg/TFMessage.msg").read_text()
    theirs = typestore.generate_msgdef(TYPE, ros_version=2)[0].split("\n=====")[0]
    assert vendored.strip() == theirs.strip() == "geometry_msgs/TransformStamped[] transforms"
    assert typestore.hash_rihs01(TYPE) == JAZZY_HASH


def test_serialize_round_trips_and_matches_rosbags_byte_for_byte(typestore):
    msg = rclpy_message(TRANSFORMS)
    data = serialize_message(msg)
    assert deserialize_message(data, TFMessage) == msg
    assert values(deserialize_message(data, TFMessage)) == TRANSFORMS
    reference = bytes(typestore.serialize_cdr(rosbags_message(typestore, TRANSFORMS), TYPE))
    # no padding anywhere: header, sequence length, and per transform its stamp, two strings
    # (length, characters, NUL) and seven float64
    unpadded = 4 + 4 + sum(8 + 4 + len(p) + 1 + 4 + len(c) + 1 + 7 * 8
                           for _, _, p, c, _, _ in TRANSFORMS)
    assert len(reference) == unpadded, "TRANSFORMS' names no longer avoid CDR padding"
    assert data == reference


def test_padded_messages_read_the_same_both_ways(typestore):
    """Names of any length (padding after the strings): rosbags reads what rclpy wrote, and
    rclpy reads what rosbags wrote (zero padding), value for value."""
    transforms = [(3, 4, "world", "sawtooth_channel", (1.0, 2.0, 3.0), (0.0, 0.0, 0.0, 1.0)),
                  (5, 6, "", "a", (-0.0, 1e-300, -7.5), (1.0, 0.0, 0.0, 0.0))]
    ours = serialize_message(rclpy_message(transforms))
    assert values(typestore.deserialize_cdr(ours, TYPE)) == transforms
    theirs = bytes(typestore.serialize_cdr(rosbags_message(typestore, transforms), TYPE))
    assert values(deserialize_message(theirs, TFMessage)) == transforms


@pytest.mark.ros  # a real ROS 2 graph (own ROS_DOMAIN_ID, localhost only)
def test_a_late_joiner_gets_the_static_transforms_with_upstreams_type_hash(typestore):
    ctx = Context()
    rclpy.init(context=ctx)
    ex = SingleThreadedExecutor(context=ctx)
    topic = "/test_tf2_msgs/tf_static"
    try:
        broadcaster = Node("tf2_msgs_broadcaster", context=ctx)
        pub = broadcaster.create_publisher(TFMessage, topic, STATIC)
        ex.add_node(broadcaster)
        assert pub.get_subscription_count() == 0  # nobody listens yet
        pub.publish(rclpy_message(TRANSFORMS))
        ex.spin_once(timeout_sec=0.1)

        listener = Node("tf2_msgs_listener", context=ctx)
        received: list[TFMessage] = []
        listener.create_subscription(TFMessage, topic, received.append, STATIC)
        ex.add_node(listener)
        end = time.monotonic() + 30.0
        while not received:
            assert time.monotonic() < end, "the late joiner got no TFMessage"
            ex.spin_once(timeout_sec=0.05)
        assert len(received) == 1 and values(received[0]) == TRANSFORMS

        # the type hash the graph announces, as RViz, Foxglove or tf2 would see it
        infos = listener.get_publishers_info_by_topic(topic)
        assert [i.topic_type for i in infos] == [TYPE]
        assert str(infos[0].topic_type_hash) == typestore.hash_rihs01(TYPE) == JAZZY_HASH
        assert infos[0].qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
    finally:
        ex.shutdown()
        rclpy.try_shutdown(context=ctx)
