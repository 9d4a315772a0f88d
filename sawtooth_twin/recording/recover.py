# SPDX-License-Identifier: MIT
"""``sawtooth-twin recover``: a recording cut short (e.g. the node was killed with SIGKILL, or
its disk filled up) or damaged, rewritten as a complete, indexed MCAP -- the role of ``mcap
recover`` or ``ros2 bag reindex``.

Everything the shared reader (:mod:`sawtooth_twin.recording.reader`) reads of the input --
every record that passed its checks: the complete chunks of a file cut short, all but the
damaged parts of a damaged one, which it names in its warnings -- is copied: the header's
profile and library, every schema and channel (with its metadata: QoS, type hash), every
metadata record and attachment, every message (log and publish time, sequence, bytes
unchanged; in log-time order through the summary, else in file order); the mcap writer then
adds chunk and message indexes, the summary and the CRCs (chunks, data section, summary), so
indexed readers (``mcap.reader.make_reader``, rosbag2's MCAP plugin, the ``rosbags`` library)
open it. The output is written beside it under a temporary name and renamed when complete, so a
failed recovery (a full disk too) leaves no half file.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from mcap.writer import CompressionType, Writer

from .reader import Recording, RecordingError, mcap_file


@dataclass(frozen=True)
class Recovered:
    """What a recovery wrote: messages and topics copied, the last log time [s], whether the
    input lacked its summary (False: it was complete, and was copied as it was), the reader's
    warning about a file cut short (None for a complete one) and its count of damaged parts
    skipped ('' or '; N damaged parts skipped ...')."""
    out: Path
    messages: int
    topics: int
    t_end: float
    was_cut: bool
    warning: str | None
    note: str = ""


def default_output(path: Path) -> Path:
    """``RUN.mcap`` -> ``RUN.recovered.mcap`` beside it."""
    return path.with_name(f"{path.stem}.recovered.mcap")


def recover(path: str | Path, *, out: str | Path | None = None,
            overwrite: bool = False) -> Recovered:
    """Write every complete record of ``path`` to ``out`` (default :func:`default_output`) as
    a complete, indexed MCAP. RecordingError (nothing written) when the input cannot be read,
    when ``out`` is the input, or exists and ``overwrite`` is False."""
    src = mcap_file(path)
    dst = default_output(src) if out is None else Path(out)
    if not dst.parent.is_dir():
        raise RecordingError(f"cannot write {dst}: no directory {dst.parent}")
    if dst.exists() and dst.resolve() == src.resolve():
        raise RecordingError(f"--out {dst} is the input; give another file")
    if dst.exists() and not overwrite:
        raise RecordingError(f"{dst} exists; give another --out (or --overwrite)")
    part = dst.with_name(dst.name + ".part")
    with Recording(src) as rec:
        if rec.index.message_count() == 0 and rec.cut_short:
            raise RecordingError(f"{src} was cut short (no summary) after "
                                 f"{rec.index.records} complete records, before any complete "
                                 "message: nothing to recover")
        warning = rec.cut_warning(doing="recovering")
        try:
            with part.open("wb") as fh:
                messages, topics, last_ns = _copy(rec, fh)
            if messages == 0 and rec.damage:
                raise RecordingError(f"{src} holds no message outside its damaged parts: "
                                     "nothing to recover")
            os.replace(part, dst)
        except OSError as exc:
            raise RecordingError(f"cannot write {dst}: {exc.strerror or exc}; nothing "
                                 "written") from None
        finally:
            if part.exists():
                part.unlink()
    return Recovered(out=dst, messages=messages, topics=topics, t_end=last_ns * 1e-9,
                     was_cut=rec.recovered, warning=warning, note=rec.damage_note())


def _copy(rec: Recording, fh) -> tuple[int, int, int]:
    """Copy what the reader reads; (messages, topics with messages, last log time [ns])."""
    index = rec.index
    writer = Writer(fh, compression=CompressionType.ZSTD, enable_data_crcs=True)
    writer.start(profile=index.profile or "", library=index.library)
    schema_ids = {0: 0}                          # input id -> output id (0: no schema)
    for sid, schema in sorted(index.schemas.items()):
        schema_ids[sid] = writer.register_schema(name=schema.name, encoding=schema.encoding,
                                                 data=schema.data)
    channel_ids = {}
    for cid, channel in sorted(index.channels.items()):
        if channel.schema_id not in schema_ids:
            raise RecordingError(f"{rec.path}: channel {channel.topic} names schema "
                                 f"{channel.schema_id}, which the file does not hold")
        channel_ids[cid] = writer.register_channel(
            topic=channel.topic, message_encoding=channel.message_encoding,
            schema_id=schema_ids[channel.schema_id], metadata=dict(channel.metadata))
    for name, values in index.metadata_records:
        writer.add_metadata(name, values)
    for a in rec.attachments():
        writer.add_attachment(create_time=a.create_time, log_time=a.log_time, name=a.name,
                              media_type=a.media_type, data=a.data)
    used: set[int] = set()
    messages = last = 0
    for channel, message in rec.raw_messages():
        writer.add_message(channel_id=channel_ids[channel.id], log_time=message.log_time,
                           data=message.data, publish_time=message.publish_time,
                           sequence=message.sequence)
        messages += 1
        used.add(channel.id)
        last = max(last, message.log_time)
    writer.finish()
    return messages, len(used), last
