# SPDX-License-Identifier: MIT
"""Where the twin node's messages go: its topics (``interface.TOPICS``: publishers, and the
subscriptions of the drive commands), and with every message published or received, the MCAP
recording (``recorder.py``, rosbag2's conventions, log time = simulated time) and the live rerun
stream (``viz/live.py``, which never blocks the node), when they are open. The messages
themselves are built by ``msg_adapters`` from the twin's frames. A recording that fails (a full
disk, ...) stops with one ERROR line and a call of ``on_recording_failed``; the topics go on.

Every publisher takes rclpy's QoS overrides (``OVERRIDES``), read-only parameters set at
start: ``-p qos_overrides./particles/cloud.publisher.reliability:=reliable`` makes the cloud
reliable for a bag recorder (the name is the topic's fully qualified one, namespace included).
The recording notes each topic's QoS as offered, overrides applied."""
from __future__ import annotations

import copy
import math
from typing import Any, Callable

import numpy as np
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSPolicyKind, QoSProfile, ReliabilityPolicy
from rclpy.qos_overriding_options import QoSOverridingOptions
from std_msgs.msg import Float64

import msg_adapters as ma

from ..dependencies import require
from ..engine.geometry import ChannelGeometry
from .interface import TOPICS
from .parameters import ParameterRefused
from .recorder import McapRecorder, RecordingFailed
from .twin import Frame

# the QoS policies a publisher's parameters override, and their allowed values (rclpy's names)
OVERRIDES = (QoSPolicyKind.RELIABILITY, QoSPolicyKind.DURABILITY, QoSPolicyKind.HISTORY,
             QoSPolicyKind.DEPTH)
OVERRIDABLE = {kind.name.lower(): tuple(m.name.lower() for m in enum if m.name != "UNKNOWN")
               for kind, enum in ((QoSPolicyKind.RELIABILITY, ReliabilityPolicy),
                                  (QoSPolicyKind.DURABILITY, DurabilityPolicy),
                                  (QoSPolicyKind.HISTORY, HistoryPolicy))} | {"depth": int}


class Outputs:
    """The node's publishers and subscriptions (``on_command(key, msg, info)`` gets each
    command with rclpy's MessageInfo), the recording and the live stream; ``frame_id`` names
    the frame of the poses, clouds and markers, ``radius`` [m] is the spheres' (their z),
    ``tracers`` marks the tracer spheres; ``on_recording_failed(failure)`` hears of a recording
    stopped by a write error (``recording_failure`` keeps it)."""

    def __init__(self, node: Node, on_command: Callable[[str, Float64, dict], None], *,
                 frame_id: str, radius: float, tracers: np.ndarray,
                 on_recording_failed: Callable[[RecordingFailed], None] = lambda f: None
                 ) -> None:
        self._logger = node.get_logger()
        self._on_recording_failed = on_recording_failed
        self.recording_failure: RecordingFailed | None = None
        self.frame_id = frame_id
        self.radius = radius
        self.tracers = tracers
        self.ids = list(range(len(tracers)))
        self.recorder: McapRecorder | None = None
        self.live = None  # a viz.live.LiveStream while streaming
        self.pubs = {key: overridable_publisher(node, t.type, t.name, t.qos)
                     for key, t in TOPICS.items() if not t.inbound}
        self.subs = {key: node.create_subscription(
            t.type, t.name, lambda m, info, key=key: on_command(key, m, info), t.qos)
            for key, t in TOPICS.items() if t.inbound}
        # fully qualified names, resolved once (the recorder needs one per message)
        self.topic_names = {key: end.topic_name
                            for key, end in {**self.pubs, **self.subs}.items()}

    # ------------------------------------------------------------------ opening and closing
    def open_recording(self, path: str, *, overwrite: bool, metadata: dict[str, str]) -> None:
        """Record every topic to the MCAP file ``path`` (``metadata``: the sawtooth_twin
        record); FileExistsError without ``overwrite``."""
        rec = McapRecorder(path, overwrite=overwrite, metadata={"sawtooth_twin": metadata})
        for end in (*self.pubs.values(), *self.subs.values()):
            rec.add_topic(end.topic_name, end.msg_type, end.qos_profile)
        self.recorder = rec

    def open_live(self, url: str, *, name: str, velocities: bool, scene_yaml: str) -> None:
        """Stream to the rerun viewer at ``url``."""
        require("rerun")  # optional: MissingDependency in one line when it is not installed
        # rerun loads only for a node that streams to it
        from ..viz.live import LiveStream
        self.live = LiveStream(url, name=name, radius=self.radius, velocities=velocities,
                               scene_yaml=scene_yaml)

    def close_recording(self) -> None:
        """Close the MCAP recording, if one is open, and log where it is."""
        if self.recorder is not None and not self.recorder.closed:
            try:
                self.recorder.close()
            except RecordingFailed as failure:
                self._recording_failed(failure)
                return
            self._logger.info(f"recording closed: {self.recorder.path} "
                              f"({self.recorder.message_count} messages)")

    def _recording_failed(self, failure: RecordingFailed) -> None:
        """The recorder stopped (it raises once): one ERROR line, then the node hears of it."""
        self.recording_failure = failure
        self._logger.error(str(failure))
        self._on_recording_failed(failure)

    def close_live(self) -> None:
        """Send what the live stream holds (waiting a little for the viewer) and close it."""
        if self.live is not None:
            live, self.live = self.live, None
            c = live.close()
            self._logger.info(f"rerun stream to {live.url} closed: {c.frames_sent} frames "
                              f"sent, {c.frames_dropped} dropped")

    # ------------------------------------------------------------------ messages
    def record(self, key: str, msg: Any, stamp_ns: int) -> None:
        """Message ``msg`` of topic ``key`` (TOPICS), published or received at ``stamp_ns``,
        to the recording and the live stream, if there are."""
        if self.recorder is not None and not self.recorder.closed:
            topic = self.topic_names[key]
            try:
                if isinstance(msg, bytes):
                    self.recorder.write_serialized(topic, msg, log_time_ns=stamp_ns)
                else:
                    self.recorder.write(topic, msg, log_time_ns=stamp_ns)
            except RecordingFailed as failure:   # the twin runs on; the recording stops
                self._recording_failed(failure)
        if self.live is not None:
            self.live.offer(key, msg, stamp_ns)

    def publish(self, key: str, msg: Any, stamp_ns: int) -> None:
        """Publish ``msg`` on topic ``key`` and record it."""
        self.pubs[key].publish(msg)
        self.record(key, msg, stamp_ns)

    def publish_static_transform(self, fixed_frame_id: str, stamp_ns: int) -> None:
        """``fixed_frame_id`` -> ``frame_id`` on /tf_static (identity)."""
        self.publish("tf_static", ma.static_transform(fixed_frame_id, self.frame_id,
                                                      stamp_ns=stamp_ns), stamp_ns)

    def publish_markers(self, geom: ChannelGeometry | None, stamp_ns: int) -> None:
        """The channel's walls and cell boundaries (nothing for a scene without a channel)."""
        if geom is None:
            return
        walls = list(geom.polylines)
        half = max(float(abs(p[:, 0]).max()) for p in walls)
        cells = [[(-half, k * geom.cell_length), (half, k * geom.cell_length)]
                 for k in range(geom.cells)]
        msg = ma.channel_markers(walls, cells, stamp_ns=stamp_ns, frame_id=self.frame_id, z=0.0,
                                 line_width=0.001)
        self.publish("markers", msg, stamp_ns)

    def publish_frame(self, f: Frame) -> None:
        """One frame: the clock, the poses, the cloud, and the drift speed once it exists."""
        ns = f.stamp_ns
        self.publish("clock", ma.clock_msg(ns), ns)
        self.publish("poses", ma.pose_array_cdr(
            f.positions, f.rotation_vectors, stamp_ns=ns, frame_id=self.frame_id,
            z=self.radius), ns)
        self.publish("cloud", ma.particle_cloud(
            f.positions, f.velocities, self.ids, self.tracers, z=self.radius, stamp_ns=ns,
            frame_id=self.frame_id), ns)
        if math.isfinite(f.drift):
            self.publish("drift", Float64(data=f.drift), ns)
            self.publish("drift_stamped", ma.drift_twist(f.drift, stamp_ns=ns,
                                                         frame_id=self.frame_id), ns)


def overridable_publisher(node: Node, msg_type: type, topic: str, qos: QoSProfile):
    """A publisher of ``msg_type`` on ``topic`` with ``qos`` as the QoS overrides given at start
    change it (rclpy declares and applies them); a bad override is a ParameterRefused naming
    it and what is allowed. The profile is copied: rclpy writes the overrides into the one it
    is given, and the table's profiles are shared."""
    prefix = f"qos_overrides.{node.resolve_topic_name(topic)}.publisher."
    for policy, allowed in OVERRIDABLE.items():
        name = prefix + policy
        # declared untyped to see what was given, then left to rclpy to declare as its own
        given = node.declare_parameter(name, None, ParameterDescriptor(
            dynamic_typing=True)).value
        node.undeclare_parameter(name)
        if given is None:
            continue
        ok = (type(given) is int and given >= 1 if allowed is int
              else isinstance(given, str) and given.lower() in allowed)
        if not ok:
            what = "an integer >= 1" if allowed is int else ", ".join(allowed)
            raise ParameterRefused(f"parameter {name} = {given!r}: allowed {what}")
    return node.create_publisher(msg_type, topic, copy.copy(qos),
                                 qos_overriding_options=QoSOverridingOptions(OVERRIDES))
