# SPDX-License-Identifier: MIT
"""MCAP recording: everything written is read back by readers that share no code with the
writer (mcap_ros2's own .msg parser and CDR decoder, mcap's streaming reader, rerun's Rust MCAP
importer), the schema text is checked against the type descriptions rosidl installed, the type
hash against the one the ROS graph reports, and a SIGKILLed writer leaves its flushed chunks."""
from __future__ import annotations

import array
import json
import sys
import textwrap
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray
from mcap.exceptions import EndOfFile
from mcap.reader import make_reader
from mcap.records import DataEnd, Message
from mcap.stream_reader import StreamReader
from rclpy.duration import Duration, Infinite
from rclpy.qos import (
    QoSDurabilityPolicy,
    QoSHistoryPolicy,
    QoSLivelinessPolicy,
    QoSProfile,
    QoSReliabilityPolicy,
)
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float64
from visualization_msgs.msg import MarkerArray

import msg_adapters as ma
from sawtooth_twin.ros.metadata_crc import metadata_crc
from sawtooth_twin.ros.recorder import McapRecorder, message_definition, qos_metadata, type_hash
from tests.support import kept_values, kill_writer_when

pytestmark = pytest.mark.ros  # nodes on a real ROS 2 graph

with warnings.catch_warnings():  # the module warns that it is deprecated, on import
    warnings.simplefilter("ignore", DeprecationWarning)
    from mcap_ros2.reader import read_ros2_messages

TYPES = [PoseArray, PointCloud2, MarkerArray, Float64, Clock, DiagnosticArray]
N = 126
FRAME_NS = 33_333_333
# rmw/qos_string_conversions: every policy string rosbag2 may write
RMW_STRINGS = {"system_default", "keep_last", "keep_all", "reliable", "best_effort",
               "best_available", "transient_local", "volatile", "automatic", "manual_by_topic",
               "unknown"}
ROSBAG2_QOS_KEYS = ["history", "depth", "reliability", "durability", "deadline", "lifespan",
                    "liveliness", "liveliness_lease_duration", "avoid_ros_namespace_conventions"]


def share(full_type: str, suffix: str) -> Path:
    """Installed interface file of ``pkg/msg/Type`` (the venv's share/ folder)."""
    pkg, ns, name = full_type.split("/")
    return Path(sys.prefix) / "share" / pkg / ns / f"{name}{suffix}"


def full_name(t: type) -> str:
    return f"{t.__module__.split('.')[0]}/msg/{t.__name__}"


# --- a recording of every type the node publishes -------------------------------------------

def topics() -> dict[str, tuple[type, QoSProfile]]:
    latched = QoSProfile(depth=1, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
    return {
        "/particles": (PoseArray, QoSProfile(depth=5)),
        "/twin/particles/cloud": (PointCloud2, QoSProfile(depth=5)),
        "/twin/channel": (MarkerArray, latched),
        "/twin/drift": (Float64, QoSProfile(depth=10)),
        "/clock": (Clock, QoSProfile(depth=1, reliability=QoSReliabilityPolicy.BEST_EFFORT)),
        "/diagnostics": (DiagnosticArray, QoSProfile(depth=10)),
    }


def frames(rng, count=10):
    """(topic, log_time_ns, message) in publication order, with 126-sphere states."""
    walls = [np.c_[np.full(5, -0.01), np.linspace(0, 0.3, 5)],
             np.c_[np.full(5, 0.01), np.linspace(0, 0.3, 5)]]
    cells = np.stack([np.c_[[-0.01, 0.01], [y, y]] for y in (0.0, 0.1, 0.2)])
    out = [("/twin/channel", 0, ma.channel_markers(walls, cells, stamp_ns=0, frame_id="channel",
                                                   z=0.0, line_width=0.0005))]
    for k in range(count):
        t = k * FRAME_NS
        pos = rng.uniform(-0.01, 0.01, (N, 2))
        out += [
            ("/clock", t, ma.clock_msg(t)),
            ("/particles", t, ma.pose_array(pos, rng.uniform(-3, 3, (N, 2)), stamp_ns=t,
                                            frame_id="channel", z=0.006)),
            ("/twin/particles/cloud", t, ma.particle_cloud(
                pos, rng.normal(0, 0.1, (N, 2)), np.arange(N), rng.random(N) < 0.1, z=0.006,
                stamp_ns=t, frame_id="channel")),
            ("/twin/drift", t, Float64(data=-1e-3 * k - 1e-17)),
            ("/diagnostics", t, ma.diagnostic_array(
                [ma.Status("sawtooth_twin: simulation", "OK" if k % 2 else "WARN", "running",
                           values={"real_time_factor": 1.9 + k})], stamp_ns=t)),
        ]
    return out


@pytest.fixture
def recording(tmp_path, rng):
    path = tmp_path / "run.mcap"
    written = frames(rng)
    meta = {"sawtooth_twin": {"scene_yaml": "seed: 0\n", "radius": "0.006",
                              "frame_id": "channel", "version": "0.1.0"}}
    with McapRecorder(path, chunk_size=16384, metadata=meta) as rec:
        for topic, (t, qos) in topics().items():
            rec.add_topic(topic, t, qos)
        for topic, t, msg in written:
            rec.write(topic, msg, log_time_ns=t)
        count = rec.message_count
    assert rec.closed and count == len(written)
    return path, written, meta


def assert_same(ours, theirs, where="msg", ros_type=""):
    """Field-by-field equality of an rclpy message and mcap_ros2's decoded one (a float32
    field holds a Python float on our side, its float32 rounding on the wire)."""
    if hasattr(ours, "get_fields_and_field_types"):
        for name, field_type in ours.get_fields_and_field_types().items():
            assert_same(getattr(ours, name), getattr(theirs, name), f"{where}.{name}",
                        field_type)
    elif ros_type == "float":
        assert np.float32(ours) == np.float32(theirs), where
    elif isinstance(ours, list) and ours and hasattr(ours[0], "get_fields_and_field_types"):
        assert len(ours) == len(theirs), where
        for i, (a, b) in enumerate(zip(ours, theirs)):
            assert_same(a, b, f"{where}[{i}]")
    elif isinstance(ours, (list, array.array, np.ndarray)):
        assert list(ours) == list(theirs), where
    elif isinstance(ours, bytes) and len(ours) == 1:  # a ROS `byte`
        assert theirs in (ours, ours[0]), where
    else:
        assert ours == theirs, where


def test_every_message_type_decodes_back_with_mcap_ros2(recording):
    path, written, _ = recording
    decoded = list(read_ros2_messages(str(path)))
    assert len(decoded) == len(written)
    expected = {t: [(lt, m) for tp, lt, m in written if tp == t] for t in topics()}
    got: dict[str, list] = {}
    for d in decoded:
        got.setdefault(d.channel.topic, []).append(d)
    assert set(got) == set(topics())
    for topic, items in expected.items():
        msg_type = topics()[topic][0]
        assert len(got[topic]) == len(items)
        for seq, ((log_time, msg), d) in enumerate(zip(items, got[topic]), start=1):
            assert d.log_time_ns == log_time and d.publish_time_ns == log_time
            assert d.sequence_count == seq
            assert d.schema.name == full_name(msg_type) and d.schema.encoding == "ros2msg"
            assert d.channel.message_encoding == "cdr"
            assert_same(msg, d.ros_msg, topic)


def test_pre_serialised_pose_arrays_decode_like_the_message(tmp_path, rng):
    """write_serialized with msg_adapters.pose_array_cdr: mcap_ros2's own CDR reader gets the
    PoseArray that pose_array builds."""
    path = tmp_path / "raw.mcap"
    pos, rot = rng.uniform(-0.01, 0.01, (N, 2)), rng.uniform(-3, 3, (N, 2))
    kw = dict(stamp_ns=7 * FRAME_NS, frame_id="channel", z=0.006)
    with McapRecorder(path) as rec:
        rec.add_topic("/particles", PoseArray, QoSProfile(depth=5))
        rec.write_serialized("/particles", ma.pose_array_cdr(pos, rot, **kw),
                             log_time_ns=7 * FRAME_NS)
    (decoded,) = read_ros2_messages(str(path))
    assert_same(ma.pose_array(pos, rot, **kw), decoded.ros_msg)


def test_header_summary_and_metadata(recording):
    path, written, meta = recording
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
        assert summary.statistics.message_count == len(written)
        assert summary.statistics.channel_count == len(topics())
        assert summary.statistics.schema_count == len(TYPES)
        assert len(summary.chunk_indexes) > 1  # 16 KiB chunks: several
        header = reader.get_header()
        # each record as given, and its check: the CRC-32 of header and record (issue 24)
        assert {(m.name, tuple(sorted(m.metadata.items()))) for m in reader.iter_metadata()} \
            == {(k, tuple(sorted({**v, "crc32": metadata_crc(header.profile, header.library,
                                                             k, v)}.items())))
                for k, v in meta.items()}
        assert metadata_crc(header.profile, header.library, "sawtooth_twin",
                            {**meta["sawtooth_twin"], "radius": "0.007"}) \
            != metadata_crc(header.profile, header.library, "sawtooth_twin",
                            meta["sawtooth_twin"])
    with open(path, "rb") as f:   # the data section's CRC is written, and right: mcap's own
        records = list(StreamReader(f, validate_crcs=True).records)   # check raises if not
    (data_end,) = [r for r in records if isinstance(r, DataEnd)]
    assert data_end.data_section_crc != 0
    with pytest.raises(ValueError, match="crc32"):   # the recorder's own key
        McapRecorder(path.with_name("other.mcap"), metadata={"x": {"crc32": "0"}})
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        for channel in summary.channels.values():
            assert set(channel.metadata) == {"offered_qos_profiles", "topic_type_hash"}
            t = topics()[channel.topic][0]
            assert channel.metadata["topic_type_hash"] == type_hash(t)
            assert summary.schemas[channel.schema_id].data.decode() == message_definition(t)


def test_rerun_imports_the_recording(recording):
    """rerun's MCAP importer (Rust) reads every topic and decodes the PointCloud2 points."""
    from rerun.chunk import McapReader as RerunMcapReader
    path, written, _ = recording
    clouds = {t: ma.cloud_arrays(m) for tp, t, m in written if tp == "/twin/particles/cloud"}
    seen_topics, points = set(), {}
    for chunk in RerunMcapReader(path, timeline_type="duration_ns").stream():
        batch = chunk.to_record_batch()
        if chunk.entity_path in topics() and any(":message" in c or "Points3D" in c
                                                 for c in batch.schema.names):
            seen_topics.add(chunk.entity_path)
        if chunk.entity_path == "/twin/particles/cloud" and \
                "Points3D:positions" in batch.schema.names:
            times = batch.column("message_log_time").cast("int64").to_pylist()  # ns
            for t, pts in zip(times, batch.column("Points3D:positions").to_pylist()):
                points[t] = np.array(pts, dtype=np.float32)
    assert seen_topics == set(topics())
    assert set(points) == set(clouds)
    for t, c in clouds.items():
        np.testing.assert_array_equal(points[t], np.c_[c["x"], c["y"], c["z"]])


# --- the schema text ------------------------------------------------------------------------

def rosbag2_order(full_type: str) -> list[str]:
    """Dependencies of ``full_type`` in rosbag2's order (depth first, siblings sorted by
    ``pkg/Type``, each once), from the type description JSON that rosidl installed (not from
    the .msg text the recorder parses)."""
    desc = json.loads(share(full_type, ".json").read_text())["type_description_msg"]
    types = {d["type_name"]: d for d in [desc["type_description"],
                                         *desc["referenced_type_descriptions"]]}
    short = lambda name: name.replace("/msg/", "/")  # noqa: E731
    seen, order = set(), []

    def visit(name):
        children = {f["type"]["nested_type_name"] for f in types[name]["fields"]} - {""}
        for child in sorted(children, key=short):
            if child not in seen:
                seen.add(child)
                order.append(child)
                visit(child)

    visit(full_type)
    assert set(order) == set(types) - {full_type}  # the JSON's closure, every type reached
    return order


@pytest.mark.parametrize("msg_type", TYPES + [PointCloud2], ids=lambda t: t.__name__)
def test_definition_follows_rosbag2(msg_type):
    full = full_name(msg_type)
    text = message_definition(msg_type)
    sections = text.split("\n" + "=" * 80 + "\n")
    assert sections[0] == share(full, ".msg").read_text()  # root verbatim, no MSG: line
    names = []
    for section in sections[1:]:
        head, body = section.split("\n", 1)
        assert head.startswith("MSG: ") and "/msg/" not in head
        name = head[len("MSG: "):]
        pkg, typ = name.split("/")
        assert body == share(f"{pkg}/msg/{typ}", ".msg").read_text()  # verbatim
        names.append(f"{pkg}/msg/{typ}")
    assert len(names) == len(set(names)), "a dependency appears twice"
    assert names == rosbag2_order(full)


def test_marker_array_definition_order():
    """The nested case spelled out: MarkerArray -> Marker -> ..., Pose's Quaternion right after
    Pose, Header's Time inside sensor_msgs/CompressedImage (its first user), never repeated."""
    heads = [line[5:] for line in message_definition(MarkerArray).splitlines()
             if line.startswith("MSG: ")]
    assert heads[0] == "visualization_msgs/Marker"
    assert heads.index("geometry_msgs/Quaternion") == heads.index("geometry_msgs/Pose") + 1
    assert heads.index("builtin_interfaces/Time") == heads.index("std_msgs/Header") + 1
    assert heads.index("std_msgs/Header") == heads.index("sensor_msgs/CompressedImage") + 1
    assert len(heads) == len(set(heads)) == 12


# --- channel metadata -----------------------------------------------------------------------

def unusual_qos() -> QoSProfile:
    return QoSProfile(history=QoSHistoryPolicy.KEEP_ALL, depth=3,
                      reliability=QoSReliabilityPolicy.BEST_EFFORT,
                      durability=QoSDurabilityPolicy.TRANSIENT_LOCAL,
                      deadline=Duration(seconds=0, nanoseconds=500_000_000),
                      lifespan=Duration(seconds=2, nanoseconds=5),
                      liveliness=QoSLivelinessPolicy.MANUAL_BY_TOPIC,
                      liveliness_lease_duration=Infinite,
                      avoid_ros_namespace_conventions=True)


def check_qos_entry(entry: dict, qos: QoSProfile) -> None:
    assert list(entry) == ROSBAG2_QOS_KEYS
    for key in ("history", "reliability", "durability", "liveliness"):
        assert entry[key] in RMW_STRINGS
    assert QoSHistoryPolicy.get_from_short_key(entry["history"]) == qos.history
    assert QoSReliabilityPolicy.get_from_short_key(entry["reliability"]) == qos.reliability
    assert QoSDurabilityPolicy.get_from_short_key(entry["durability"]) == qos.durability
    assert QoSLivelinessPolicy.get_from_short_key(entry["liveliness"]) == qos.liveliness
    assert entry["depth"] == qos.depth
    for key in ("deadline", "lifespan", "liveliness_lease_duration"):
        d = entry[key]
        assert set(d) == {"sec", "nsec"} and 0 <= d["nsec"] < 1_000_000_000
        assert d["sec"] * 1_000_000_000 + d["nsec"] == getattr(qos, key).nanoseconds
    assert entry["avoid_ros_namespace_conventions"] is qos.avoid_ros_namespace_conventions


def test_channel_qos_metadata_in_the_file(tmp_path):
    path = tmp_path / "qos.mcap"
    qos = unusual_qos()
    with McapRecorder(path) as rec:
        rec.add_topic("/twin/drift", Float64, qos)
        rec.write("/twin/drift", Float64(data=1.0), log_time_ns=1)
    with open(path, "rb") as f:
        (channel,) = make_reader(f).get_summary().channels.values()
    entries = yaml.safe_load(channel.metadata["offered_qos_profiles"])
    assert isinstance(entries, list) and len(entries) == 1
    check_qos_entry(entries[0], qos)
    # rmw's infinite duration, as rosbag2 writes it
    assert entries[0]["liveliness_lease_duration"] == {"sec": 9223372036, "nsec": 854775807}


def test_qos_metadata_lists_one_entry_per_publisher():
    profiles = [QoSProfile(depth=10), unusual_qos()]
    entries = yaml.safe_load(qos_metadata(profiles))
    assert len(entries) == 2
    for entry, qos in zip(entries, profiles):
        check_qos_entry(entry, qos)


def test_type_hash_is_the_one_the_ros_graph_reports():
    import rclpy
    from rclpy.context import Context
    context = Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node("recording_hash_probe", context=context)
        for i, t in enumerate(TYPES):
            node.create_publisher(t, f"/hash_probe/t{i}", QoSProfile(depth=1))
        for i, t in enumerate(TYPES):
            deadline = time.monotonic() + 5.0
            while not (infos := node.get_publishers_info_by_topic(f"/hash_probe/t{i}")):
                assert time.monotonic() < deadline, "own publisher not in the graph"
                time.sleep(0.01)
            assert str(infos[0].topic_type_hash) == type_hash(t), t.__name__
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)


# --- crash safety ---------------------------------------------------------------------------

WRITER = textwrap.dedent("""
    import sys, time
    from rclpy.qos import QoSProfile
    from std_msgs.msg import Float64
    from sawtooth_twin.ros.recorder import McapRecorder

    # 1 MiB chunks never fill here: only the timed flushes end chunks.
    rec = McapRecorder(sys.argv[1], chunk_size=1 << 20, flush_interval=0.05)
    rec.add_topic("/twin/drift", Float64, QoSProfile(depth=10))
    i = 0
    while True:
        rec.write("/twin/drift", Float64(data=float(i)), log_time_ns=i * 1_000_000)
        i += 1
        print(rec.flushed_count, flush=True)
        time.sleep(0.001)
""")


def test_sigkilled_writer_leaves_every_flushed_message(tmp_path):
    script, path = tmp_path / "writer.py", tmp_path / "killed.mcap"
    script.write_text(WRITER)
    # start-up included; then write 1.5 s more after the first flush
    flushed = kill_writer_when(script, path, lambda n, since_first: n > 0 and since_first > 1.5,
                               timeout=30.0)
    assert flushed > 10

    values, footer_seen = [], False
    with open(path, "rb") as f:
        try:
            for record in StreamReader(f, validate_crcs=True).records:
                if isinstance(record, Message):
                    values.append(deserialize_message(record.data, Float64).data)
                footer_seen = footer_seen or type(record).__name__ == "Footer"
        except EndOfFile:
            pass  # the file stops where the kill stopped the writer
    assert not footer_seen
    assert len(values) >= flushed
    assert values == [float(i) for i in range(len(values))]  # every one, in order, intact

    from rerun.chunk import McapReader as RerunMcapReader  # its recovery of a cut file
    info = RerunMcapReader(path, recover=True).info()
    assert info.summary_source == "reconstructed"
    assert info.message_count == len(values)


def test_full_chunks_reach_the_file_without_a_flush(tmp_path):
    """With timed flushes off, a chunk that fills is on disk (seen through another file
    handle, as after a kill) at once: at most one chunk's worth of messages is pending."""
    path, chunk = tmp_path / "size.mcap", 1024
    rec = McapRecorder(path, chunk_size=chunk, flush_interval=3600.0, compression="none")
    rec.add_topic("/twin/drift", Float64, QoSProfile(depth=10))
    for i in range(500):
        rec.write("/twin/drift", Float64(data=float(i)), log_time_ns=i)
    values, _ = kept_values(path)
    record_bytes = 1 + 8 + 2 + 4 + 8 + 8 + 12  # MCAP Message record of a 12-byte CDR Float64
    assert values == [float(i) for i in range(len(values))]
    assert 500 - len(values) <= chunk // record_bytes + 1
    rec.close()


# --- refusals and lifecycle -----------------------------------------------------------------

def test_refuses_to_overwrite(tmp_path):
    path = tmp_path / "old.mcap"
    path.write_bytes(b"precious")
    with pytest.raises(FileExistsError, match="overwrite") as err:
        McapRecorder(path)
    assert str(path) in str(err.value)
    assert path.read_bytes() == b"precious"
    with McapRecorder(path, overwrite=True) as rec:
        rec.add_topic("/clock", Clock, QoSProfile(depth=1))
        rec.write("/clock", ma.clock_msg(5), log_time_ns=5)
    decoded = list(read_ros2_messages(str(path)))
    assert [ma.clock_nanoseconds(d.ros_msg) for d in decoded] == [5]


def test_errors_name_what_was_wrong(tmp_path):
    rec = McapRecorder(tmp_path / "e.mcap")
    rec.add_topic("/twin/drift", Float64, QoSProfile(depth=10))
    rec.add_topic("/twin/drift", Float64, QoSProfile(depth=10))  # same again: fine
    with pytest.raises(ValueError, match="/twin/drift"):
        rec.add_topic("/twin/drift", Clock, QoSProfile(depth=10))
    with pytest.raises(ValueError, match="fully qualified"):
        rec.add_topic("particles", PoseArray, QoSProfile(depth=10))
    with pytest.raises(ValueError, match="add_topic"):
        rec.write("/nope", Float64(data=1.0), log_time_ns=0)
    with pytest.raises(TypeError, match="Float64"):
        rec.write("/twin/drift", Clock(), log_time_ns=0)
    with pytest.raises(TypeError, match="nanoseconds"):
        rec.write("/twin/drift", Float64(data=1.0), log_time_ns=0.5)
    rec.write("/twin/drift", Float64(data=1.0), log_time_ns=0)
    rec.close()
    rec.close()  # idempotent
    with pytest.raises(RuntimeError, match="closed"):
        rec.write("/twin/drift", Float64(data=1.0), log_time_ns=1)
    with pytest.raises(RuntimeError, match="closed"):
        rec.add_topic("/clock", Clock, QoSProfile(depth=1))
    assert rec.message_count == 1
    with pytest.raises(TypeError, match="strings to strings"):
        McapRecorder(tmp_path / "m.mcap", metadata={"sawtooth_twin": {"radius": 0.006}})
    with pytest.raises(FileNotFoundError, match="does not exist"):
        McapRecorder(tmp_path / "no" / "such.mcap")
    with pytest.raises(ValueError, match="chunk_size"):
        McapRecorder(tmp_path / "c.mcap", chunk_size=0)
    assert not (tmp_path / "m.mcap").exists() and not (tmp_path / "c.mcap").exists()
