"""Replay an MCAP recorded by the twin node into rerun (an .rrd file and/or a live viewer).

The recording contract (rosbag2 conventions, independent of rclpy): profile ``ros2``, schemas
``ros2msg``, messages ``cdr``; a message's log time is its *simulated* time in ns; topics are
fully qualified, possibly under a namespace ``<ns>``:

- ``<ns>/particles/cloud`` sensor_msgs/msg/PointCloud2 (x, y, z [m], vx, vy [m/s], id, tracer)
- ``<ns>/channel/markers`` visualization_msgs/msg/MarkerArray (ns "walls": LINE_STRIPs,
  ns "cells": one LINE_LIST)
- ``<ns>/drift_speed``, ``<ns>/shaker/amplitude`` [m], ``<ns>/shaker/frequency`` [Hz]
  std_msgs/msg/Float64
- ``/diagnostics`` diagnostic_msgs/msg/DiagnosticArray (``/clock`` is not needed)
- metadata record ``sawtooth_twin`` with string values, among them ``radius`` [m] and
  ``scene_yaml``.

Rerun layout, timeline ``sim_time`` (a duration): ``channel/walls``, ``channel/cells`` (static
LineStrips2D), ``spheres`` (Points2D, radii = sphere radius, tracers in another colour),
``spheres/velocity`` (Arrows2D, optional), ``plots/drift_speed``, ``plots/amplitude``,
``plots/frequency`` (Scalars), ``scene`` (static TextDocument of the scene YAML) and
``diagnostics`` (TextLog). Units stay SI: metres and seconds.

Reading: by the shared reader (``reader.py``): a cleanly closed file through its summary
(indexed, messages in log-time order); a file without a valid summary and footer -- a recording
cut short, e.g. by SIGKILL, which the recorder leaves with every completed chunk intact -- by a
streaming pass over its complete records, in file order; replay then warns on stderr and
``ReplaySummary.recovered`` is True. It makes two passes (topics and counts first, then the
messages), so memory stays bounded. A file that does not start with the MCAP magic, or whose
complete part holds no cloud message, is refused.
"""
from __future__ import annotations

import math
import os
import shutil
import sys
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

# rerun reads this when it is imported: no telemetry unless the user asked for it.
os.environ.setdefault("RERUN_TELEMETRY_ENABLED", "false")

import numpy as np  # noqa: E402
import rerun as rr  # noqa: E402
import rerun.blueprint as rrb  # noqa: E402
from tqdm import tqdm  # noqa: E402

from ..recording.reader import (METADATA_NAME, Index, Recording, RecordingError,  # noqa: E402
                     mcap_file)

APP_ID = "sawtooth_twin"
TIMELINE = "sim_time"

CLOUD = ("/particles/cloud", "sensor_msgs/msg/PointCloud2")
MARKERS = ("/channel/markers", "visualization_msgs/msg/MarkerArray")
SCALARS = {  # rerun entity -> (topic suffix, schema)
    "plots/drift_speed": ("/drift_speed", "std_msgs/msg/Float64"),
    "plots/amplitude": ("/shaker/amplitude", "std_msgs/msg/Float64"),
    "plots/frequency": ("/shaker/frequency", "std_msgs/msg/Float64"),
}
DIAGNOSTICS = ("/diagnostics", "diagnostic_msgs/msg/DiagnosticArray")

ARROW_SECONDS = 0.05
"""Velocity arrows show the displacement over this time [s] (v = 0.2 m/s -> 10 mm arrow)."""
SPHERE_RGB = (150, 155, 165)     # steel
TRACER_RGB = (230, 85, 13)       # orange
ARROW_RGB = (60, 120, 220)
FLUSH_FRAMES = 256               # frames buffered before one columnar send (bounds memory)

# sensor_msgs/PointField datatypes -> numpy scalar codes (without byte order)
_POINTFIELD_TYPES = {1: "i1", 2: "u1", 3: "i2", 4: "u2", 5: "i4", 6: "u4", 7: "f4", 8: "f8"}
_MARKER_LINE_STRIP, _MARKER_LINE_LIST, _MARKER_ADD = 4, 5, 0
_DIAG_LEVELS = {0: "INFO", 1: "WARN", 2: "ERROR", 3: "DEBUG"}   # OK, WARN, ERROR, STALE
class ReplayError(RecordingError):
    """The input cannot be replayed; the message names what was wrong and what is allowed."""


@dataclass(frozen=True)
class ReplaySummary:
    """What a replay logged."""

    frames: int                      # sphere frames (cloud messages) logged
    entities: tuple[str, ...]        # rerun entity paths logged, sorted
    t_start: float                   # first and last simulated time logged [s]
    t_end: float
    namespace: str                   # "" for the root namespace
    rrd: Path | None                 # the file written, if any
    recovered: bool = False          # True: no valid summary, read by streaming its records

    @property
    def span(self) -> float:
        """Simulated time covered [s]."""
        return self.t_end - self.t_start


@dataclass(frozen=True)
class Topics:
    """The topics of one namespace in a recording (None: absent)."""

    namespace: str
    cloud: str
    markers: str | None = None
    scalars: dict[str, str] = field(default_factory=dict)   # rerun entity -> topic
    diagnostics: str | None = None


def _schema_name(name: str) -> str:
    """'pkg/Type' and 'pkg/msg/Type' name the same message."""
    parts = name.split("/")
    return f"{parts[0]}/msg/{parts[-1]}" if len(parts) in (2, 3) else name


def _ns_label(ns: str) -> str:
    return ns or "/"


def _normalise_ns(ns: str) -> str:
    ns = ns.strip().rstrip("/")
    return ns if not ns or ns.startswith("/") else "/" + ns


def find_topics(channels: dict[str, str], namespace: str | None = None) -> Topics:
    """Pick the topics of one namespace.

    ``channels`` maps each topic to its schema name. A namespace is the prefix of a
    ``.../particles/cloud`` topic of type PointCloud2; with several, ``namespace`` must choose.
    """
    suffix, cloud_schema = CLOUD
    found = {t[: -len(suffix)]: t for t, s in channels.items()
             if t.endswith(suffix) and _schema_name(s) == cloud_schema}
    if not found:
        wrong = [f"{t} ({s})" for t, s in channels.items() if t.endswith(suffix)]
        hint = (f"; {', '.join(wrong)} has the wrong type" if wrong else
                f"; topics present: {', '.join(sorted(channels)) or 'none'}")
        raise ReplayError(f"no '<namespace>{suffix}' topic of type {cloud_schema} in the "
                          f"recording{hint}")
    if namespace is None:
        if len(found) > 1:
            raise ReplayError("several namespaces in the recording, choose one with "
                              f"--namespace: {', '.join(_ns_label(n) for n in sorted(found))}")
        ns = next(iter(found))
    else:
        ns = _normalise_ns(namespace)
        if ns not in found:
            raise ReplayError(f"namespace {_ns_label(ns)!r} not in the recording; allowed: "
                              f"{', '.join(_ns_label(n) for n in sorted(found))}")

    def pick(topic: str, schema: str) -> str | None:
        if topic not in channels:
            return None
        if _schema_name(channels[topic]) != schema:
            raise ReplayError(f"topic {topic} has type {channels[topic]}, expected {schema}")
        return topic

    diag = pick(ns + DIAGNOSTICS[0], DIAGNOSTICS[1]) if ns else None
    return Topics(namespace=ns, cloud=found[ns], markers=pick(ns + MARKERS[0], MARKERS[1]),
                  scalars={e: t for e, (suf, s) in SCALARS.items()
                           if (t := pick(ns + suf, s)) is not None},
                  diagnostics=diag or pick(*DIAGNOSTICS))


def decode_cloud(msg: Any) -> dict[str, np.ndarray]:
    """A decoded sensor_msgs/PointCloud2 -> one native-endian array per field (length N).

    Reads the layout from ``msg.fields`` (offset, datatype, count), ``point_step``,
    ``row_step`` and ``is_bigendian``; fields with count > 1 give (N, count) arrays.
    """
    order = ">" if msg.is_bigendian else "<"
    names, formats, offsets = [], [], []
    for f in msg.fields:
        code = _POINTFIELD_TYPES.get(f.datatype)
        if code is None:
            raise ReplayError(f"PointCloud2 field {f.name!r} has datatype {f.datatype}; "
                              f"allowed: {sorted(_POINTFIELD_TYPES)}")
        names.append(f.name)
        formats.append((order + code, (f.count,)) if f.count > 1 else order + code)
        offsets.append(f.offset)
    dtype = np.dtype({"names": names, "formats": formats, "offsets": offsets,
                      "itemsize": msg.point_step})
    width, height = msg.width, msg.height
    row_bytes = width * msg.point_step
    data = np.frombuffer(bytes(msg.data), dtype=np.uint8)
    if msg.row_step < row_bytes or data.size < msg.row_step * height:
        raise ReplayError(f"PointCloud2 of {width} x {height} points, point_step "
                          f"{msg.point_step}, row_step {msg.row_step} does not fit its "
                          f"{data.size} bytes of data")
    rows = data[: msg.row_step * height].reshape(height, msg.row_step)[:, :row_bytes]
    points = np.ascontiguousarray(rows).view(dtype).reshape(-1)
    return {n: points[n].astype(points[n].dtype.newbyteorder("=")) for n in names}


def _pose_matrix(pose: Any) -> tuple[np.ndarray, np.ndarray]:
    """geometry_msgs/Pose -> (3x3 rotation, translation)."""
    q = pose.orientation
    x, y, z, w = q.x, q.y, q.z, q.w
    n = x * x + y * y + z * z + w * w
    if n == 0.0:   # an unset quaternion (all zero) means identity in RViz too
        return np.eye(3), np.array([pose.position.x, pose.position.y, pose.position.z])
    s = 2.0 / n
    rot = np.array([[1 - s * (y * y + z * z), s * (x * y - z * w), s * (x * z + y * w)],
                    [s * (x * y + z * w), 1 - s * (x * x + z * z), s * (y * z - x * w)],
                    [s * (x * z - y * w), s * (y * z + x * w), 1 - s * (x * x + y * y)]])
    return rot, np.array([pose.position.x, pose.position.y, pose.position.z])


def marker_strips(marker: Any) -> list[np.ndarray]:
    """A LINE_STRIP or LINE_LIST marker -> 2-D polylines [m] in the marker's frame.

    The marker's pose is applied; a LINE_LIST gives one two-point strip per segment.
    """
    pts = np.array([[p.x, p.y, p.z] for p in marker.points], dtype=np.float64).reshape(-1, 3)
    rot, trans = _pose_matrix(marker.pose)
    xy = (pts @ rot.T + trans)[:, :2]
    if marker.type == _MARKER_LINE_STRIP:
        return [xy] if len(xy) >= 2 else []
    if marker.type == _MARKER_LINE_LIST:
        return [xy[i:i + 2] for i in range(0, len(xy) - 1, 2)]
    return []


def _rgba(color: Any) -> tuple[int, int, int, int] | None:
    """std_msgs/ColorRGBA (0-1 floats) -> RGBA bytes; None when unset (all zero)."""
    c = (color.r, color.g, color.b, color.a)
    if not any(c):
        return None
    return tuple(int(round(255 * min(max(v, 0.0), 1.0))) for v in c)  # type: ignore[return-value]


def _diag_level(level: int | bytes) -> str | None:
    """DiagnosticStatus level (a ROS ``byte``: int here, bytes from rclpy) -> rerun level."""
    return _DIAG_LEVELS.get(level[0] if isinstance(level, bytes) else int(level))


def _log_markers(rec: rr.RecordingStream, msg: Any, logged: set[str]) -> None:
    """Log the walls and cells of one MarkerArray as static line strips."""
    groups: dict[str, tuple[list[np.ndarray], list[Any], list[float]]] = {}
    for m in msg.markers:
        if m.action != _MARKER_ADD or m.ns not in ("walls", "cells"):
            continue
        strips = marker_strips(m)
        strips_, colors, radii = groups.setdefault(f"channel/{m.ns}", ([], [], []))
        strips_ += strips
        colors += [_rgba(m.color)] * len(strips)
        radii += [0.5 * m.scale.x] * len(strips)   # scale.x is the line width [m]
    for entity, (strips, colors, radii) in groups.items():
        if not strips:
            continue
        rec.log(entity, rr.LineStrips2D(
            strips,
            colors=colors if all(c is not None for c in colors) else None,
            radii=radii if all(r > 0 for r in radii) else None), static=True)
        logged.add(entity)


class _SphereBuffer:
    """Frames of spheres buffered and sent with ``send_columns`` (far fewer calls than log)."""

    def __init__(self, rec: rr.RecordingStream, radius: float, velocities: bool) -> None:
        self.rec, self.radius, self.velocities = rec, radius, velocities
        self._clear()

    def _clear(self) -> None:
        self.times: list[int] = []
        self.pos: list[np.ndarray] = []
        self.rgb: list[np.ndarray] = []
        self.vel: list[np.ndarray] = []

    def add(self, t_ns: int, cols: dict[str, np.ndarray], topic: str) -> None:
        missing = [k for k in ("x", "y") + (("vx", "vy") if self.velocities else ())
                   if k not in cols]
        if missing:
            raise ReplayError(f"{topic} at {t_ns * 1e-9:.6g} s lacks the field(s) "
                              f"{', '.join(missing)}; it has {', '.join(cols)}")
        order = np.argsort(cols["id"], kind="stable") if "id" in cols else slice(None)
        xy = np.column_stack([cols["x"], cols["y"]]).astype(np.float32)[order]
        tracer = (cols["tracer"] != 0)[order] if "tracer" in cols else np.zeros(len(xy), bool)
        self.times.append(t_ns)
        self.pos.append(xy)
        self.rgb.append(np.where(tracer[:, None], TRACER_RGB, SPHERE_RGB).astype(np.uint8))
        if self.velocities:
            v = np.column_stack([cols["vx"], cols["vy"]]).astype(np.float32)[order]
            self.vel.append(v * ARROW_SECONDS)
        if len(self.times) >= FLUSH_FRAMES:
            self.flush()

    def flush(self) -> None:
        if not self.times:
            return
        lengths = np.array([len(p) for p in self.pos])
        pos = np.concatenate(self.pos)
        time = rr.TimeColumn(TIMELINE, duration=np.array(self.times, dtype="timedelta64[ns]"))
        self.rec.send_columns("spheres", indexes=[time], columns=rr.Points2D.columns(
            positions=pos, radii=np.full(len(pos), self.radius, np.float32),
            colors=np.concatenate(self.rgb)).partition(lengths))
        if self.velocities:
            self.rec.send_columns("spheres/velocity", indexes=[time], columns=rr.Arrows2D.columns(
                origins=pos, vectors=np.concatenate(self.vel),
                colors=np.tile(np.array(ARROW_RGB, np.uint8), (len(pos), 1))
            ).partition(lengths))
        self._clear()


def _blueprint(scalars: Iterable[str]) -> rrb.Blueprint:
    """The channel and spheres in one 2-D view, each drive/drift series in its own plot."""
    return rrb.Blueprint(rrb.Horizontal(
        rrb.Spatial2DView(origin="/", contents=["/channel/**", "/spheres/**"], name="channel"),
        rrb.Vertical(*(rrb.TimeSeriesView(origin=e, name=e.split("/")[-1]) for e in scalars)),
        column_shares=[3, 1]), collapse_panels=False)


def _close(rec: rr.RecordingStream, rrd_path: Path | None) -> None:
    """Flush every sink and close them (the .rrd gets its footer)."""
    try:
        rec.flush()
    except RuntimeError as exc:   # the gRPC sink never reached the viewer
        done = f"; {rrd_path} was written" if rrd_path is not None else ""
        raise ReplayError(f"the rerun viewer did not receive the data ({exc}){done}") from exc
    finally:
        rec.disconnect()


def _viewer_executable() -> str | None:
    """The ``rerun`` viewer on PATH, else the one installed beside this Python (a venv that
    was not activated); None lets rerun search and report."""
    found = shutil.which("rerun")
    if found:
        return found
    sibling = Path(sys.executable).with_name("rerun")
    return str(sibling) if sibling.is_file() else None


def _radius(meta_records: dict[str, dict[str, str]], path: Path, radius: float | None
            ) -> tuple[float, dict[str, str]]:
    meta = meta_records.get(METADATA_NAME, {})
    if radius is None:
        if "radius" not in meta:
            raise ReplayError(f"{path} has no '{METADATA_NAME}' metadata with a 'radius'; "
                              "give the sphere radius with --radius [m]")
        try:
            radius = float(meta["radius"])
        except ValueError:
            raise ReplayError(f"metadata {METADATA_NAME}.radius = {meta['radius']!r} is not a "
                              "number; give the sphere radius with --radius [m]") from None
    if not (math.isfinite(radius) and radius > 0):
        raise ReplayError(f"sphere radius {radius!r} m: allowed a finite number > 0")
    return radius, meta


def _select(index: Index, path: Path, namespace: str | None) -> tuple[Topics, int]:
    """The topics to replay and their message count (0: unknown)."""
    if index.profile != "ros2":
        raise ReplayError(f"{path} has MCAP profile {index.profile!r}; allowed: 'ros2'")
    schemas = index.schemas
    channels = {c.topic: schemas[c.schema_id].name if c.schema_id in schemas else ""
                for c in index.channels.values()}
    topics = find_topics(channels, namespace)
    wanted = _wanted(topics)
    for c in index.channels.values():
        if c.topic in wanted:
            enc = schemas[c.schema_id].encoding if c.schema_id in schemas else "(no schema)"
            if c.message_encoding != "cdr" or enc != "ros2msg":
                raise ReplayError(f"topic {c.topic} is {c.message_encoding!r} with schema "
                                  f"encoding {enc!r}; allowed: 'cdr' with 'ros2msg'")
    if index.counts is None:
        return topics, 0
    per_topic: dict[str, int] = {}
    for cid, n in index.counts.items():
        if cid in index.channels:
            topic = index.channels[cid].topic
            per_topic[topic] = per_topic.get(topic, 0) + n
    if per_topic.get(topics.cloud, 0) == 0:
        what = "complete messages" if index.recovered else "messages"
        raise ReplayError(f"{topics.cloud} in {path} has no {what}: nothing to replay")
    return topics, sum(per_topic.get(t, 0) for t in wanted)


def _wanted(topics: Topics) -> list[str]:
    return [t for t in (topics.cloud, topics.markers, topics.diagnostics,
                        *topics.scalars.values()) if t is not None]


def _recovery_warning(index: Index, path: Path, topics: Topics, total: int) -> str:
    """What a streaming replay says on stderr: how much of the file is there."""
    times = [t for cid, t in index.last_ns.items()
             if cid in index.channels and index.channels[cid].topic in _wanted(topics)
             and index.channels[cid].topic != topics.markers]
    frames = sum(n for cid, n in (index.counts or {}).items()
                 if cid in index.channels and index.channels[cid].topic == topics.cloud)
    what = ("was cut short (no summary)" if not index.complete else
            "has no valid summary section")
    return (f"warning: {path} {what}: replaying the {total} complete messages up to "
            f"t = {max(times) * 1e-9:.6g} s ({frames} sphere frames), read record by record")


def _recording(name: str, rrd_path: Path | None, spawn: bool,
               blueprint: rrb.Blueprint) -> rr.RecordingStream:
    """A recording stream writing to the .rrd file, the spawned viewer, or both."""
    rec = rr.RecordingStream(APP_ID)
    # Only the simulated time is meaningful; the replay's wall clock is not.
    rec.set_log_time_enabled(False)
    rec.set_log_tick_enabled(False)
    if spawn:
        try:
            rr.spawn(connect=False, executable_path=_viewer_executable(), recording=rec)
        except RuntimeError as exc:    # no viewer executable, or it would not start
            raise ReplayError(f"cannot open the rerun viewer: {exc}") from exc
        sinks: list[Any] = [rr.GrpcSink()]
        if rrd_path is not None:
            sinks.append(rr.FileSink(str(rrd_path)))
        rec.set_sinks(*sinks, default_blueprint=blueprint)
    else:
        assert rrd_path is not None
        rec.save(rrd_path, default_blueprint=blueprint)
    rec.send_recording_name(name)
    return rec


def _output(path: Path, rrd: str | Path | None, spawn: bool) -> Path | None:
    """The .rrd to write: as given, or beside the MCAP when there is no viewer either."""
    if rrd is None:
        return None if spawn else path.with_suffix(".rrd")
    out = Path(rrd)
    if not out.parent.is_dir():
        raise ReplayError(f"cannot write {out}: no directory {out.parent}")
    if out.exists() and out.resolve() == path.resolve():
        raise ReplayError(f"--rrd {out} is the input MCAP; give another file")
    return out


def replay(mcap_path: str | Path, *, rrd: str | Path | None = None, spawn: bool = False,
           velocities: bool = False, namespace: str | None = None,
           radius: float | None = None, progress: bool = True) -> ReplaySummary:
    """Log a twin recording (MCAP) to rerun.

    ``rrd``: write the recording to this .rrd file (headless). ``spawn``: open a rerun viewer
    and stream to it. With neither, the .rrd goes next to the MCAP (``RUN.rrd``).
    ``velocities``: add velocity arrows (displacement over ``ARROW_SECONDS``).
    ``namespace``: which twin, when the file holds several. ``radius`` [m]: the sphere radius,
    overriding the recording's metadata (needed when the metadata is absent).
    ``progress``: a progress bar over the messages.
    A file without a valid summary (cut short) is replayed as far as its records are complete,
    with a warning on stderr and ``recovered`` True in the summary.
    Raises ``ReplayError`` on input that cannot be replayed.
    """
    try:
        return _replay(mcap_path, rrd=rrd, spawn=spawn, velocities=velocities,
                       namespace=namespace, radius=radius, progress=progress)
    except ReplayError:
        raise
    except RecordingError as exc:      # from the shared reader: the same words, our class
        raise ReplayError(str(exc)) from None


def _replay(mcap_path: str | Path, *, rrd: str | Path | None, spawn: bool, velocities: bool,
            namespace: str | None, radius: float | None, progress: bool) -> ReplaySummary:
    path = mcap_file(mcap_path)
    rrd_path = _output(path, rrd, spawn)
    with Recording(path) as recording:
        index = recording.index
        try:
            topics, total = _select(index, path, namespace)
        except ReplayError as exc:
            if recording.cut_short:
                raise ReplayError(f"{path} was cut short (no summary) after {index.records} "
                                  f"complete records: {exc}") from None
            raise
        sphere_radius, meta = _radius(index.metadata, path, radius)
        if index.recovered:
            print(_recovery_warning(index, path, topics, total), file=sys.stderr, flush=True)
        name = f"{path.stem} {topics.namespace}" if topics.namespace else path.stem
        rec = _recording(name, rrd_path, spawn, _blueprint(topics.scalars))
        logged: set[str] = set()
        if "scene_yaml" in meta:
            rec.log("scene", rr.TextDocument(f"```yaml\n{meta['scene_yaml'].rstrip()}\n```",
                                             media_type="text/markdown"), static=True)
            logged.add("scene")
        spheres = _SphereBuffer(rec, sphere_radius, velocities)
        series: dict[str, tuple[list[int], list[float]]] = {e: ([], []) for e in topics.scalars}
        entity_of = {t: e for e, t in topics.scalars.items()}
        frames, times = 0, []
        messages = recording.messages(_wanted(topics))
        try:
            with tqdm(total=total or None, unit="msg", disable=not progress, mininterval=0.5,
                      desc=f"replay {path.name}") as bar:
                for _schema, channel, message, msg in messages:
                    topic, t = channel.topic, message.log_time
                    bar.update()
                    if topic == topics.markers:      # static: not part of the time span
                        _log_markers(rec, msg, logged)
                        continue
                    times.append(t)
                    if topic == topics.cloud:
                        spheres.add(t, decode_cloud(msg), topic)
                        frames += 1
                    elif topic in entity_of:
                        ts, vs = series[entity_of[topic]]
                        ts.append(t)
                        vs.append(float(msg.data))
                    else:   # diagnostics: few messages, logged row by row
                        rec.set_time(TIMELINE, duration=np.timedelta64(t, "ns"))
                        for st in msg.status:
                            rec.log("diagnostics", rr.TextLog(
                                f"{st.name}: {st.message}", level=_diag_level(st.level)))
                            logged.add("diagnostics")
            spheres.flush()
            for entity, (ts, vs) in series.items():
                if ts:
                    rec.send_columns(entity, indexes=[rr.TimeColumn(
                        TIMELINE, duration=np.array(ts, dtype="timedelta64[ns]"))],
                        columns=rr.Scalars.columns(scalars=np.array(vs)))
                    logged.add(entity)
        finally:
            messages.close()     # the streaming read's file, now rather than at collection
            _close(rec, rrd_path)
    if frames == 0:
        raise ReplayError(f"{topics.cloud} in {path} has no messages: nothing to replay")
    logged |= {"spheres"} | ({"spheres/velocity"} if velocities else set())
    return ReplaySummary(frames=frames, entities=tuple(sorted(logged)),
                         t_start=min(times) * 1e-9, t_end=max(times) * 1e-9,
                         namespace=topics.namespace, rrd=rrd_path, recovered=index.recovered)
