# SPDX-License-Identifier: MIT
"""MCAP recording in the conventions of rosbag2 (Jazzy) with its MCAP storage plugin.

What a file holds, as ``ros2 bag record -s mcap`` would write it:

- header profile ``ros2``; one schema per message type, named ``pkg/msg/Type``, encoding
  ``ros2msg``, data = the concatenated message definition of :func:`message_definition`;
- one channel per topic, message encoding ``cdr``, channel metadata ``offered_qos_profiles``
  (:func:`qos_metadata`) and ``topic_type_hash`` (:func:`type_hash`, ``RIHS01_...``);
- messages serialised by rclpy (the rmw's own CDR), sequence = 1, 2, ... per channel;
- chunks compressed with zstd (the mcap C++ writer's default that rosbag2 keeps), and at close
  the summary (schemas, channels, statistics, chunk and metadata indexes).

Crash safety: every record the mcap writer emits goes straight to the operating system (no
user-space buffer), and the chunk in progress is ended when it passes ``chunk_size`` bytes or
when ``flush_interval`` wall seconds have passed since the last flush (checked on each write;
:meth:`McapRecorder.flush` forces one). A process killed with SIGKILL therefore leaves every
completed chunk readable by a streaming reader (``mcap.stream_reader.StreamReader`` or
``rerun mcap convert --recover``); only the summary and the chunk in progress are lost, and
``sawtooth-twin recover`` (``recover.py``) rewrites such a file as a complete, indexed one. The
file is not fsync'ed: a power cut can still lose what the kernel had not written out.

Convention of the sawtooth_twin node:

- ``log_time`` = ``publish_time`` = the message's SIMULATED time in nanoseconds (what
  ``ros2 bag record --use-sim-time`` gives), so a replay lines up with the simulation clock;
- topic names fully qualified (``/particles``, ``/twin/particles/cloud``, ``/clock``);
- one metadata record named ``sawtooth_twin`` with string values (the node fills
  ``scene_yaml``, ``radius``, ``frame_id``, ``version``); the recorder adds ``crc32`` to every
  metadata record (``metadata_crc.py``: its check, and the header's), and writes the data
  section's CRC in DataEnd, so that a reader can tell a damaged record from an intact one.

rosbag2 also writes a ``rosbag2`` metadata record and a ``metadata.yaml`` beside the file; this
recorder writes neither (every reader used here works from the MCAP records alone).
"""
from __future__ import annotations

import json
import os
import re
import sys
import threading
import time
from functools import lru_cache
from importlib.metadata import version
from pathlib import Path
from typing import Sequence

import yaml
from mcap.writer import LIBRARY_IDENTIFIER, CompressionType, Writer
from rclpy.duration import Duration
from rclpy.exceptions import InvalidTopicNameException
from rclpy.qos import (
    QoSDurabilityPolicy,
    QoSHistoryPolicy,
    QoSLivelinessPolicy,
    QoSProfile,
    QoSReliabilityPolicy,
)
from rclpy.serialization import serialize_message
from rclpy.validate_full_topic_name import validate_full_topic_name

from .interface import type_name
from .metadata_crc import CRC_KEY, metadata_crc
from .record_file import Opener, RecordFile, RecordingFailed, open_unbuffered

PROFILE = "ros2"
SCHEMA_ENCODING = "ros2msg"
MESSAGE_ENCODING = "cdr"
DELIMITER = "=" * 80 + "\n"

# rmw's policy strings (rmw/qos_string_conversions.h), as rosbag2 writes them since metadata
# version 9 (Jazzy); an unknown value is written "unknown".
_HISTORY = {QoSHistoryPolicy.SYSTEM_DEFAULT: "system_default",
            QoSHistoryPolicy.KEEP_LAST: "keep_last", QoSHistoryPolicy.KEEP_ALL: "keep_all"}
_RELIABILITY = {QoSReliabilityPolicy.SYSTEM_DEFAULT: "system_default",
                QoSReliabilityPolicy.RELIABLE: "reliable",
                QoSReliabilityPolicy.BEST_EFFORT: "best_effort",
                QoSReliabilityPolicy.BEST_AVAILABLE: "best_available"}
_DURABILITY = {QoSDurabilityPolicy.SYSTEM_DEFAULT: "system_default",
               QoSDurabilityPolicy.TRANSIENT_LOCAL: "transient_local",
               QoSDurabilityPolicy.VOLATILE: "volatile",
               QoSDurabilityPolicy.BEST_AVAILABLE: "best_available"}
_LIVELINESS = {QoSLivelinessPolicy.SYSTEM_DEFAULT: "system_default",
               QoSLivelinessPolicy.AUTOMATIC: "automatic",
               QoSLivelinessPolicy.MANUAL_BY_TOPIC: "manual_by_topic",
               QoSLivelinessPolicy.BEST_AVAILABLE: "best_available"}

_COMPRESSION = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4,
                "none": CompressionType.NONE}

# rosbag2_cpp/local_message_definition_source.cpp: field types at line starts of a .msg.
_MSG_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_PRIMITIVES = frozenset({"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16",
                         "uint16", "int32", "uint32", "int64", "uint64", "string"})


# --- message types and their installed interface files ---------------------------------------

def _share_dirs(package: str) -> list[Path]:
    """Candidate share/<package> folders: the ament index first, then this interpreter's prefix
    (the venv, where the pip-installed ROS packages put their share/ without setting
    AMENT_PREFIX_PATH)."""
    dirs = []
    if os.environ.get("AMENT_PREFIX_PATH"):  # optional: an ament install has the index
        from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
        try:
            dirs.append(Path(get_package_share_directory(package)))
        except PackageNotFoundError:
            pass
    for prefix in dict.fromkeys([sys.prefix, sys.base_prefix]):
        dirs.append(Path(prefix) / "share" / package)
    return dirs


def _interface_file(full_type: str, suffix: str) -> Path:
    package, namespace, name = full_type.split("/")
    tried = []
    for share in _share_dirs(package):
        path = share / namespace / f"{name}{suffix}"
        if path.is_file():
            return path
        tried.append(str(path))
    raise FileNotFoundError(f"no {suffix} file for {full_type}; looked in: {', '.join(tried)}")


@lru_cache(maxsize=None)
def _msg_text(full_type: str) -> str:
    return _interface_file(full_type, ".msg").read_text(encoding="utf-8")


def _msg_dependencies(text: str, package: str) -> list[str]:
    """Sorted, unique ``pkg/Type`` names a .msg text uses (rosbag2's parse_msg_dependencies)."""
    deps = set()
    for match in _MSG_FIELD_TYPE.finditer(text):
        name = match.group(1)
        if name in _PRIMITIVES:
            continue
        deps.add(name if "/" in name else f"{package}/{name}")
    return sorted(deps)  # std::set<std::string> order


@lru_cache(maxsize=None)
def _definition(full_type: str) -> str:
    seen: set[str] = set()

    def append(full: str, depth: int) -> str:
        if depth <= 0:
            raise RecursionError(f"message definition of {full_type} nests too deep")
        package = full.split("/")[0]
        result = _msg_text(full)
        for dep in _msg_dependencies(result, package):
            if dep not in seen:
                seen.add(dep)
                pkg, name = dep.split("/")
                result += "\n" + DELIMITER + f"MSG: {dep}\n" + append(f"{pkg}/msg/{name}",
                                                                    depth - 1)
        return result

    return append(full_type, 50)


def message_definition(msg_type: type) -> str:
    """The concatenated message definition rosbag2 (Jazzy) stores as a ``ros2msg`` schema.

    The root's .msg verbatim, then every message type it uses, depth first, each once, the
    types used by one message in alphabetical order of ``pkg/Type``, each after a newline, a
    line of 80 ``=`` and ``MSG: pkg/Type``. The .msg files come from the installed share/
    folders (ament index, else this interpreter's prefix).
    """
    return _definition(type_name(msg_type))


@lru_cache(maxsize=None)
def _type_hash(full_type: str) -> str:
    path = _interface_file(full_type, ".json")
    for entry in json.loads(path.read_text(encoding="utf-8")).get("type_hashes", []):
        if entry.get("type_name") == full_type:
            return entry["hash_string"]
    raise LookupError(f"{path} lists no type hash for {full_type}")


def type_hash(msg_type: type) -> str:
    """The type description hash (``RIHS01_<sha256 hex>``) of a message type: the one the
    rosidl build generated into the installed share/<pkg>/msg/<Type>.json, which is what the
    type support and hence the ROS graph (and so rosbag2's ``topic_type_hash``) report."""
    return _type_hash(type_name(msg_type))


# --- QoS ------------------------------------------------------------------------------------

def _duration(d: Duration) -> dict[str, int]:
    sec, nsec = divmod(int(d.nanoseconds), 1_000_000_000)
    return {"sec": sec, "nsec": nsec}


def _qos_entry(qos: QoSProfile) -> dict:
    if not isinstance(qos, QoSProfile):
        raise TypeError(f"expected an rclpy.qos.QoSProfile, got {qos!r}")
    return {
        "history": _HISTORY.get(qos.history, "unknown"),
        "depth": int(qos.depth),
        "reliability": _RELIABILITY.get(qos.reliability, "unknown"),
        "durability": _DURABILITY.get(qos.durability, "unknown"),
        "deadline": _duration(qos.deadline),
        "lifespan": _duration(qos.lifespan),
        "liveliness": _LIVELINESS.get(qos.liveliness, "unknown"),
        "liveliness_lease_duration": _duration(qos.liveliness_lease_duration),
        "avoid_ros_namespace_conventions": bool(qos.avoid_ros_namespace_conventions),
    }


def qos_metadata(qos: QoSProfile | Sequence[QoSProfile]) -> str:
    """``offered_qos_profiles`` YAML: a list with one entry per publisher (give a sequence for
    several), keys in rosbag2's order, policies as rmw's strings, durations as {sec, nsec}.

    Durations are written as the profile holds them: an unset deadline, lifespan or lease
    duration is {sec: 0, nsec: 0} (rmw's "default"), not the infinity a DDS graph reports.
    """
    profiles = [qos] if isinstance(qos, QoSProfile) else list(qos)
    return yaml.safe_dump([_qos_entry(q) for q in profiles], sort_keys=False,
                          default_flow_style=False).rstrip("\n")


# --- the recorder ---------------------------------------------------------------------------

def _library() -> str:
    try:
        ours = version("sawtooth_twin")
    except Exception:  # not installed: the source tree
        ours = "dev"
    return f"sawtooth_twin/{ours}; {LIBRARY_IDENTIFIER}"


class McapRecorder:
    """Writes ROS 2 messages to an MCAP file as rosbag2 (Jazzy) does (see the module docstring).

    path: the .mcap file; overwrite: replace an existing file (else FileExistsError);
    chunk_size: bytes of (uncompressed) records after which a chunk is ended; flush_interval:
    wall seconds after which the chunk in progress is ended and written (0: after every write);
    metadata: MCAP metadata records, name -> {key: value} with string keys and values;
    compression: "zstd", "lz4" or "none" (per chunk); open_file(path, mode): the raw binary
    file to write (default unbuffered ``open``; a test gives one that fails).

    A write error (ENOSPC, EIO, ...), or the file found removed at a flush or at close, stops
    the recorder (``record_file.py``): the file is cut back to its complete chunks and closed,
    ``failure`` says what happened, and the call that met it raises that
    :class:`~.record_file.RecordingFailed` (once: the recorder is closed from then on). A write
    error while opening raises OSError naming the file (nothing is left of it).

    Attributes: path; closed; failure (None, or the RecordingFailed); message_count (messages
    written); flushed_count (messages in the chunks handed whole to the OS: what survives a
    kill or a failed write).

    Thread safe; a context manager (closing on exit).
    """

    def __init__(self, path: str | Path, *, overwrite: bool = False, chunk_size: int = 65536,
                 flush_interval: float = 1.0,
                 metadata: dict[str, dict[str, str]] | None = None,
                 compression: str = "zstd", open_file: Opener = open_unbuffered) -> None:
        self.path = Path(path)
        self.closed = True  # until the file is open
        self.failure: RecordingFailed | None = None
        self.message_count = 0
        if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size <= 0:
            raise ValueError(f"chunk_size must be a positive integer [bytes], got {chunk_size!r}")
        try:
            flush_interval = float(flush_interval)
        except (TypeError, ValueError):
            raise ValueError(f"flush_interval must be a number of seconds >= 0, got "
                             f"{flush_interval!r}") from None
        if not flush_interval >= 0.0:  # also refuses NaN
            raise ValueError(f"flush_interval must be >= 0 [s], got {flush_interval}")
        if compression not in _COMPRESSION:
            raise ValueError(f"compression must be one of {', '.join(_COMPRESSION)}, got "
                             f"{compression!r}")
        records = self._check_metadata(metadata or {})
        if not self.path.parent.is_dir():
            raise FileNotFoundError(f"folder {self.path.parent} does not exist (for {self.path})")
        try:
            # "x": the existence check and the creation are one atomic step.
            raw = open_file(self.path, "wb" if overwrite else "xb")
        except FileExistsError:
            raise FileExistsError(f"{self.path} exists; pass overwrite=True to replace it") \
                from None
        self._file = RecordFile(self.path, raw)
        # the data section's CRC too (mcap's default leaves it out): with it a reader knows
        # whether anything outside the chunks' own CRCs changed
        self._writer = Writer(self._file, chunk_size=chunk_size,
                              compression=_COMPRESSION[compression], enable_data_crcs=True)
        self._flush_interval = flush_interval
        self._lock = threading.Lock()
        self._topics: dict[str, tuple[int, type, str]] = {}  # topic -> (channel, type, qos yaml)
        self._sequence: dict[int, int] = {}
        self._schemas: dict[str, int] = {}
        library = _library()
        try:
            self._writer.start(profile=PROFILE, library=library)
            for name, record in records.items():
                self._writer.add_metadata(name, {**record, CRC_KEY: metadata_crc(
                    PROFILE, library, name, record)})
            self._writer.flush()
        except OSError as exc:
            self._file.give_up(exc)
            self.path.unlink(missing_ok=True)   # a header alone records nothing
            raise OSError(exc.errno, f"cannot start the recording {self.path}: "
                          f"{RecordingFailed(self.path, exc, 0, None).reason}") from None
        self._last_flush = time.monotonic()
        self.closed = False

    @staticmethod
    def _check_metadata(metadata) -> dict[str, dict[str, str]]:
        if not isinstance(metadata, dict):
            raise TypeError(f"metadata must be a dict name -> {{key: value}}, got {metadata!r}")
        for name, record in metadata.items():
            if not isinstance(name, str) or not isinstance(record, dict):
                raise TypeError(f"metadata must map a string name to a dict, got {name!r}: "
                                f"{record!r}")
            if CRC_KEY in record:
                raise ValueError(f"metadata[{name!r}] has the key {CRC_KEY!r}, which the "
                                 "recorder writes itself (the record's check)")
            for key, value in record.items():
                if not isinstance(key, str) or not isinstance(value, str):
                    raise TypeError(f"metadata[{name!r}] must map strings to strings (MCAP "
                                    f"metadata is text); got {key!r}: {value!r}")
        return metadata

    def _check_open(self) -> None:
        if self.closed:
            raise RuntimeError(f"the recorder of {self.path} is closed")

    def add_topic(self, topic: str, msg_type: type, qos: QoSProfile) -> None:
        """Declare a channel: fully qualified ``topic``, rclpy message class, publisher QoS.

        Declaring the same topic again with the same type and QoS does nothing; with another
        type or QoS it raises ValueError.
        """
        try:
            validate_full_topic_name(topic)
        except (InvalidTopicNameException, TypeError, AttributeError) as err:
            raise ValueError(f"topic must be a fully qualified ROS name such as /particles, "
                             f"got {topic!r}: {err}") from None
        full = type_name(msg_type)
        qos_yaml = qos_metadata(qos)
        definition, hash_string = message_definition(msg_type), type_hash(msg_type)  # may raise
        with self._lock:
            self._check_open()
            if topic in self._topics:
                _, old_type, old_qos = self._topics[topic]
                if old_type is msg_type and old_qos == qos_yaml:
                    return
                raise ValueError(f"topic {topic} was added as {type_name(old_type)} with other "
                                 "QoS; one topic has one type and one QoS")
            schema = self._schemas.get(full)
            if schema is None:
                schema = self._writer.register_schema(
                    name=full, encoding=SCHEMA_ENCODING, data=definition.encode("utf-8"))
                self._schemas[full] = schema
            channel = self._writer.register_channel(
                topic=topic, message_encoding=MESSAGE_ENCODING, schema_id=schema,
                metadata={"offered_qos_profiles": qos_yaml, "topic_type_hash": hash_string})
            self._topics[topic] = (channel, msg_type, qos_yaml)
            self._sequence[channel] = 0

    @property
    def topics(self) -> dict[str, str]:
        """topic -> ``pkg/msg/Type`` of the declared channels."""
        return {t: type_name(m) for t, (_, m, _) in self._topics.items()}

    def write(self, topic: str, msg, *, log_time_ns: int, publish_time_ns: int | None = None
              ) -> None:
        """Serialise ``msg`` (CDR, by rclpy) and add it to ``topic``'s channel.

        log_time_ns / publish_time_ns: integer ns (publish defaults to log); the node passes
        the simulated time of the message for both.
        """
        entry = self._topics.get(topic)
        if entry is not None and not isinstance(msg, entry[1]):
            hint = " (use write_serialized for bytes)" if isinstance(msg, (bytes, bytearray)) \
                else ""
            raise TypeError(f"topic {topic} carries {type_name(entry[1])}, got "
                            f"{type(msg).__name__}{hint}")
        self._write(topic, entry, None if entry is None else serialize_message(msg),
                    log_time_ns, publish_time_ns)

    def write_serialized(self, topic: str, data: bytes, *, log_time_ns: int,
                         publish_time_ns: int | None = None) -> None:
        """Add an already CDR-serialised message (e.g. from a raw subscription) to ``topic``."""
        self._write(topic, self._topics.get(topic), bytes(data), log_time_ns, publish_time_ns)

    def _write(self, topic, entry, data, log_time_ns, publish_time_ns) -> None:
        log = _time_ns("log_time_ns", log_time_ns)
        pub = log if publish_time_ns is None else _time_ns("publish_time_ns", publish_time_ns)
        with self._lock:
            self._check_open()
            if entry is None:
                known = ", ".join(sorted(self._topics)) or "none yet"
                raise ValueError(f"topic {topic!r} was not added (add_topic first); added: "
                                 f"{known}")
            channel = entry[0]
            self._sequence[channel] += 1
            self.message_count += 1
            self._file.handing(log)
            try:
                self._writer.add_message(channel_id=channel, log_time=log, data=data,
                                         publish_time=pub, sequence=self._sequence[channel])
                if time.monotonic() - self._last_flush >= self._flush_interval:
                    self._flush_locked()
            except OSError as exc:
                raise self._stop(exc) from None

    @property
    def flushed_count(self) -> int:
        """Messages in the chunks handed whole to the OS (what survives a kill)."""
        return self._file.kept

    def _flush_locked(self) -> None:
        """End the chunk in progress (OSError from the write); RecordingFailed, raised, when
        the file was removed meanwhile (its data would go with it at close)."""
        self._writer.flush()  # ends the chunk in progress, if it holds a message
        self._last_flush = time.monotonic()
        if self._file.removed():
            raise self._stop(None)

    def _stop(self, cause: OSError | None) -> RecordingFailed:
        """Stop recording after a write error (``cause``) or a removed file (None)."""
        self.closed = True
        self.failure = self._file.give_up(cause)
        return self.failure

    def flush(self) -> None:
        """End the chunk in progress and hand it to the OS now."""
        with self._lock:
            self._check_open()
            try:
                self._flush_locked()
            except OSError as exc:
                raise self._stop(exc) from None

    def close(self) -> None:
        """Write the last chunk and the summary and close the file; a second call does nothing.
        RecordingFailed when a write fails (or the file was removed) on the way: the file then
        keeps its complete chunks, without a summary."""
        with self._lock:
            if self.closed:
                return
            try:
                self._writer.finish()
            except OSError as exc:
                raise self._stop(exc) from None
            except BaseException:   # not the disk's doing: still leave nothing open
                self.closed = True
                self._file.close()
                raise
            if self._file.removed():
                raise self._stop(None)
            self.closed = True
            self._file.close()

    def __enter__(self) -> McapRecorder:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "closed" if self.closed else "open"
        return f"McapRecorder({str(self.path)!r}, {state}, {self.message_count} messages)"


def _time_ns(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, int) and not hasattr(value, "__index__"):
        raise TypeError(f"{name} must be integer nanoseconds, got {value!r}")
    value = int(value)
    if not 0 <= value < 2 ** 64:
        raise ValueError(f"{name} must be in [0, 2^64) ns, got {value}")
    return value


__all__ = ["McapRecorder", "RecordingFailed", "message_definition", "qos_metadata", "type_hash",
           "type_name"]
