# SPDX-License-Identifier: MIT
"""Replay an MCAP recorded by the twin node into rerun (an .rrd file and/or a live viewer).

The recording contract (rosbag2 conventions; the file is read without a ROS graph): profile ``ros2``, schemas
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

The topics are the interface's (``ros/interface.py``), their messages decoded by
``msg_adapters`` (the decoders the tests check against rclpy's own serialisation) and logged by
the rerun sink (``viz/sink.py``, which gives the rerun layout) through ``viz/feed.py``, the road
the node's live stream takes too.

Reading: by the shared reader (``reader.py``): a cleanly closed file through its summary
(indexed, messages in log-time order); a file without a valid summary and footer -- a recording
cut short, e.g. by SIGKILL, which the recorder leaves with every completed chunk intact -- by a
streaming pass over its complete records, in file order; replay then warns on stderr and
``ReplaySummary.recovered`` is True. It makes two passes (topics and counts first, then the
messages), so memory stays bounded. A damaged part is skipped with a warning (the reader's)
and counted in ``ReplaySummary.note``. A file that does not start with the MCAP magic, or whose
complete part holds no cloud message, is refused.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

from tqdm import tqdm

from ..ros.interface import TOPICS
from ..viz.feed import feed
from ..viz.sink import SERIES, RerunSink, ViewerError, blueprint, open_stream
from .reader import METADATA_NAME, Index, Recording, RecordingError, mcap_file

CLOUD = ("/" + TOPICS["cloud"].name, TOPICS["cloud"].type_name)
MARKERS = ("/" + TOPICS["markers"].name, TOPICS["markers"].type_name)
SCALARS = {entity: ("/" + TOPICS[key].name, TOPICS[key].type_name)  # entity -> suffix, schema
           for key, entity in SERIES.items()}
DIAGNOSTICS = (TOPICS["diagnostics"].name, TOPICS["diagnostics"].type_name)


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
    note: str = ""                   # the reader's count of damaged parts skipped, or ""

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
           radius: float | None = None, progress: bool = True,
           flush_frames: int | None = None) -> ReplaySummary:
    """Log a twin recording (MCAP) to rerun.

    ``rrd``: write the recording to this .rrd file (headless). ``spawn``: open a rerun viewer
    and stream to it. With neither, the .rrd goes next to the MCAP (``RUN.rrd``).
    ``velocities``: add velocity arrows (displacement over ``ARROW_SECONDS``).
    ``namespace``: which twin, when the file holds several. ``radius`` [m]: the sphere radius,
    overriding the recording's metadata (needed when the metadata is absent).
    ``progress``: a progress bar over the messages. ``flush_frames``: sphere frames the sink
    buffers before one send (default ``sink.FLUSH_FRAMES``).
    A file without a valid summary (cut short) is replayed as far as its records are complete,
    with a warning on stderr and ``recovered`` True in the summary.
    Raises ``ReplayError`` on input that cannot be replayed.
    """
    try:
        return _replay(mcap_path, rrd=rrd, spawn=spawn, velocities=velocities,
                       namespace=namespace, radius=radius, progress=progress,
                       flush_frames=flush_frames)
    except ReplayError:
        raise
    except (RecordingError, ViewerError) as exc:   # the reader's and the sink's words
        raise ReplayError(str(exc)) from None


def _replay(mcap_path: str | Path, *, rrd: str | Path | None, spawn: bool, velocities: bool,
            namespace: str | None, radius: float | None, progress: bool,
            flush_frames: int | None) -> ReplaySummary:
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
            if recording.damage:
                raise ReplayError(f"{path}, its damaged parts skipped: {exc}") from None
            raise
        sphere_radius, meta = _radius(index.metadata, path, radius)
        warning = recording.cut_warning(_wanted(topics), doing="replaying")
        if warning is not None:
            print(warning, file=sys.stderr, flush=True)
        name = f"{path.stem} {topics.namespace}" if topics.namespace else path.stem
        sink = RerunSink(open_stream(name, rrd=rrd_path, spawn=spawn,
                                     layout=blueprint(topics.scalars)),
                         radius=sphere_radius, velocities=velocities,
                         **({} if flush_frames is None else {"flush_frames": flush_frames}))
        if "scene_yaml" in meta:
            sink.scene(meta["scene_yaml"])
        key_of = {t: key for key, t in (("cloud", topics.cloud), ("markers", topics.markers),
                                        ("diagnostics", topics.diagnostics),
                                        *((k, topics.scalars.get(e)) for k, e in SERIES.items()))
                  if t is not None}
        frames, t_first, t_last = 0, None, None  # [ns] the span (memory stays bounded)
        messages = recording.messages(_wanted(topics))
        try:
            with tqdm(total=total or None, unit="msg", disable=not progress, mininterval=0.5,
                      desc=f"replay {path.name}") as bar:
                for _schema, channel, message, msg in messages:
                    topic, t = channel.topic, message.log_time
                    bar.update()
                    if topic != topics.markers:      # static: not part of the time span
                        t_first = t if t_first is None else min(t_first, t)
                        t_last = t if t_last is None else max(t_last, t)
                    try:
                        frames += feed(sink, key_of[topic], msg, t)
                    except ValueError as exc:
                        raise ReplayError(f"{topic} at {t * 1e-9:.6g} s: {exc}") from None
                    except KeyError as exc:
                        raise ReplayError(f"{topic} {exc.args[0]}") from None
            sink.flush()
        finally:
            messages.close()     # the streaming read's file, now rather than at collection
            sink.close(rrd=rrd_path)
    if frames == 0:
        raise ReplayError(f"{topics.cloud} in {path} has no messages: nothing to replay")
    return ReplaySummary(frames=frames, entities=tuple(sorted(sink.logged)),
                         t_start=t_first * 1e-9, t_end=t_last * 1e-9,
                         namespace=topics.namespace, rrd=rrd_path, recovered=index.recovered,
                         note=recording.damage_note())
