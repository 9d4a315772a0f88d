# SPDX-License-Identifier: MIT
"""Reading a twin recording (MCAP), complete, cut short or damaged: the one reader that
``replay``, ``verify``, ``recover``, ``picture`` and the demo share, so that they all read a file
the same way. Every record it uses passes its checks first (``integrity.py``).

A cleanly closed file is read through its summary (after the footer's CRC): chunks found by
the summary's chunk index, messages in log-time order. The data section's CRC, where the
writer gave one (the recorder does), is checked when the file is opened; if it fails, every
chunk is checked at once, so that the damage is known before the first message. Without one,
each chunk is checked as it is read.

A file without a usable summary -- a recording cut short (e.g. by SIGKILL, or a full disk),
which the recorder leaves with every completed chunk intact, or one whose summary is damaged
-- is read by a streaming pass over its records, in file order; :attr:`Recording.recovered`
is then True and :meth:`Recording.cut_warning` says how much is there. Opening it makes one
scan for the topics and counts, so memory stays bounded however long the file is.

**Damage is skipped, and said.** A chunk that fails its CRC, does not decompress to its stated
size or holds records that do not parse; a metadata record or attachment that fails its own
check; a record the streaming pass cannot parse: each is skipped with one warning on stderr
naming its byte range and the time range of the messages lost (:class:`~.integrity.Damage`,
in :attr:`Recording.damage`), and every command counts them in its summary line. Messages come
only from chunks that passed, so a message read is a message the twin wrote. A message that
cannot be decoded is skipped the same way. The streaming pass takes every record boundary from
the bytes themselves: after a damaged record it goes on only once a record proves itself
(passes its own CRC); else the rest of the file is one damaged range.

**Refused** with :class:`RecordingError` (one line naming the file and what is wrong; the
commands exit with status 2): a missing file, one that does not start with the MCAP magic, one
cut or damaged inside its header, and a file whose damage cannot be placed: its data section
fails its CRC, every chunk passes its own, and something the commands read has no check of its
own (a metadata record without the recorder's ``crc32``, or any record boundary of a streaming
read). A summary-read file whose metadata all carry ``crc32`` is read on, with a warning: the
damage then lies in bytes no command reads (message indexes, chunk headers' copies of the index).
"""
from __future__ import annotations

import heapq
import os
import struct
import sys
import zlib
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import IO, Any

from mcap.opcode import Opcode
from mcap.records import Attachment, Channel, ChunkIndex, Header, Message, Metadata, Schema
from mcap_ros2.decoder import DecoderFactory

from .integrity import (
    DATA_OPCODES,
    FOOTER_SIZE,
    MCAP_MAGIC,
    RECORD_HEAD,
    Damage,
    Damaged,
    Indexed,
    NoSummary,
    check_attachment,
    check_metadata,
    crc_of,
    open_chunk,
    parse,
    read_record,
    read_summary,
)

METADATA_NAME = "sawtooth_twin"   # the node's metadata record (ros/recorder.py)


class RecordingError(ValueError):
    """A recording that cannot be read; the message names the file and what is wrong."""


@dataclass
class Index:
    """What a recording holds: read from its summary, or counted by a streaming scan."""

    profile: str | None                        # header profile; None: the header is cut
    schemas: dict[int, Schema]
    channels: dict[int, Channel]
    counts: dict[int, int] | None              # channel id -> messages; None: unknown
    metadata: dict[str, dict[str, str]]        # name -> key/values (the last record of a name)
    library: str = ""                          # the header's writer library
    recovered: bool = False                    # from a streaming scan (no valid summary)
    complete: bool = True                      # the scan read to the end (False: cut short)
    records: int = 0                           # complete records the scan read
    last_ns: dict[int, int] = field(default_factory=dict)   # channel id -> last log time [ns]
    metadata_records: list[tuple[str, dict[str, str]]] = field(default_factory=list)
    attachments: list[tuple[int, int]] = field(default_factory=list)  # byte ranges, checked

    def topics(self) -> dict[str, str]:
        """topic -> schema name of every channel ("" where the schema is missing)."""
        return {c.topic: self.schemas[c.schema_id].name if c.schema_id in self.schemas else ""
                for c in self.channels.values()}

    def message_count(self, topics: Iterable[str] | None = None) -> int:
        """Messages on these topics (all with None); 0 when the counts are unknown."""
        wanted = None if topics is None else set(topics)
        return sum(n for cid, n in (self.counts or {}).items()
                   if cid in self.channels
                   and (wanted is None or self.channels[cid].topic in wanted))


def mcap_file(path: str | Path) -> Path:
    """The MCAP file itself, or the single .mcap inside a rosbag2 bag directory."""
    path = Path(path)
    if path.is_dir():
        files = sorted(path.glob("*.mcap"))
        if len(files) != 1:
            raise RecordingError(f"{path} is a directory with {len(files)} .mcap files; give "
                                 "one MCAP file (or a bag directory holding exactly one)")
        return files[0]
    if not path.is_file():
        raise RecordingError(f"no such file: {path}")
    return path


def _to_stderr(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


class Recording:
    """An MCAP recording opened for reading (see the module docstring); a context manager.

    ``index`` tells what it holds, ``damage`` what was skipped so far (each reported through
    ``warn``, default a line on stderr); :meth:`messages` decodes the messages,
    :meth:`raw_messages` gives them undecoded (what ``recover`` copies).
    """

    def __init__(self, path: str | Path, *, warn: Callable[[str], None] = _to_stderr) -> None:
        self.path = mcap_file(path)
        self.damage: list[Damage] = []
        self._warn = warn
        self._known: set[tuple] = set()            # the damage reported (a pass finds it again)
        self._orphans: dict[int, int] = {}         # channel id -> messages without a channel
        self._file: IO[bytes] | None = self.path.open("rb")
        try:
            self._size = os.fstat(self._file.fileno()).st_size
            magic = self._file.read(len(MCAP_MAGIC))
            if magic != MCAP_MAGIC:
                raise RecordingError(f"{self.path} is not a readable MCAP file (it does not "
                                     f"start with the MCAP magic {MCAP_MAGIC!r}; got {magic!r})")
            try:
                self._indexed: Indexed | None = read_summary(self._file, self._size)
                self._no_summary = ""
            except NoSummary as exc:
                self._indexed, self._no_summary = None, str(exc)
            self.index = self._open_indexed() if self._indexed else self._scan()
        except BaseException:
            self.close()
            raise

    # ------------------------------------------------------------------ damage
    def _damaged(self, damage: Damage, *, quiet: bool = False) -> None:
        """Note a damaged part once (a second pass over the file finds it again)."""
        key = (damage.start, damage.kind, damage.t_lo if damage.t_exact else None)
        if key in self._known:
            return
        self._known.add(key)
        self.damage.append(damage)
        if not quiet:
            self._warn(damage.line(self.path))

    def damage_note(self) -> str:
        """For a command's summary line: '' or '; N damaged parts skipped (see the warnings)'."""
        n = len(self.damage) + len(self._orphans)
        return f"; {n} damaged part{'s' * (n != 1)} skipped (see the warnings)" if n else ""

    def _refuse_unplaced(self, readable_on: bool) -> None:
        """The data section fails its CRC and no damaged part explains it: read on with a
        warning when every record the commands read checked (``readable_on``), else refuse."""
        if readable_on:
            self._warn(f"warning: {self.path}: its data section fails its CRC, but every chunk "
                       "and metadata record passes its own check: the damage lies in bytes no "
                       "command reads (an index, a record header); reading on")
            return
        raise RecordingError(f"{self.path} is damaged: its data section fails its CRC while "
                             "every chunk passes its own, so the damage is outside the chunks, "
                             "where it may hit what carries no check of its own (metadata, the "
                             "header, record boundaries): refused")

    # ------------------------------------------------------------------ through the summary
    def _header(self) -> Header:
        """The header record of a complete file (RecordingError when it is damaged)."""
        end = len(MCAP_MAGIC)
        try:
            self._file.seek(end)
            opcode, length = struct.unpack("<BQ", self._file.read(RECORD_HEAD))
            opcode, body = read_record(self._file, end, end + RECORD_HEAD + length)
            if opcode != Opcode.HEADER:
                raise Damaged(f"its first record has opcode {opcode:#04x}, not a header's")
            return parse(opcode, body)
        except Damaged as exc:
            raise RecordingError(f"{self.path}: its MCAP header is damaged ({exc}): "
                                 "refused") from None

    def _open_indexed(self) -> Index:
        summary = self._indexed.summary
        header = self._header()
        stats = summary.statistics
        index = Index(profile=header.profile, library=header.library,
                      schemas=dict(summary.schemas), channels=dict(summary.channels),
                      counts=dict(stats.channel_message_counts)
                      if stats and stats.channel_message_counts else None, metadata={})
        checked = []
        for mi in summary.metadata_indexes:
            try:
                opcode, body = read_record(self._file, mi.offset, mi.offset + mi.length)
                if opcode != Opcode.METADATA:
                    raise Damaged(f"opcode {opcode:#04x} where its index has a metadata record")
                record = parse(opcode, body)
                checked.append(check_metadata(record, header))
                index.metadata_records.append((record.name, dict(record.metadata)))
            except Damaged as exc:
                self._damaged(Damage(mi.offset, mi.offset + mi.length,
                                     f"metadata record {mi.name!r}", str(exc)))
        for ai in summary.attachment_indexes:
            try:
                opcode, body = read_record(self._file, ai.offset, ai.offset + ai.length)
                if opcode != Opcode.ATTACHMENT:
                    raise Damaged(f"opcode {opcode:#04x} where its index has an attachment")
                check_attachment(body)
                index.attachments.append((ai.offset, ai.offset + ai.length))
            except Damaged as exc:
                self._damaged(Damage(ai.offset, ai.offset + ai.length,
                                     f"attachment {ai.name!r}", str(exc)))
        index.metadata = dict(index.metadata_records)
        self._chunks = sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset)
        crc = self._indexed.data_crc
        if crc and crc_of(self._file, 0, self._indexed.data_end) != crc:
            for ci in self._chunks:   # place the damage before the first message is read
                self._chunk_records(ci)
            if not self.damage:
                self._refuse_unplaced(bool(checked) and all(checked))
        return index

    def _chunk_records(self, ci: ChunkIndex) -> list[Any]:
        """The checked records of the chunk ``ci`` indexes; [] (and a Damage) when it fails."""
        start, end = ci.chunk_start_offset, ci.chunk_start_offset + ci.chunk_length
        if (start, "chunk", ci.message_start_time) in self._known:
            return []
        try:
            opcode, body = read_record(self._file, start, end)
            if opcode != Opcode.CHUNK:
                raise Damaged(f"opcode {opcode:#04x} where its index has a chunk")
            return open_chunk(parse(opcode, body))
        except Damaged as exc:
            self._damaged(Damage(start, end, "chunk", str(exc), t_lo=ci.message_start_time,
                                 t_hi=ci.message_end_time, t_exact=True,
                                 channels=frozenset(ci.message_index_offsets) or None))
            return []

    def _indexed_messages(self, wanted: set[int] | None
                          ) -> Iterator[tuple[ChunkIndex, Message]]:
        """(its chunk's index, message) in log-time order (file order among equal times): a chunk
        is opened when the merge reaches its first log time, as mcap's own reader does."""
        heap = [(ci.message_start_time, 0, ci.chunk_start_offset, 0, ci)
                for ci in self._chunks
                if wanted is None or not ci.message_index_offsets
                or wanted & set(ci.message_index_offsets)]
        heapq.heapify(heap)
        while heap:
            _, kind, start, k, item = heapq.heappop(heap)
            if kind == 1:
                yield item
                continue
            for k, record in enumerate(self._chunk_records(item)):
                if isinstance(record, Message) and (wanted is None
                                                    or record.channel_id in wanted):
                    heapq.heappush(heap, (record.log_time, 1, start, k, (item, record)))

    # ------------------------------------------------------------------ record by record
    def _walk(self) -> Iterator[tuple[int, int, Any, list[Any] | None]]:
        """(start, end, record, the records inside it for a chunk) of every record of the data
        section that passes its checks, in file order; Damage for those that do not. Ends at
        DataEnd (checking the data section's CRC), at a cut (``self._cut``) or where the
        record boundaries are lost after a damaged record."""
        f, size = self._file, self._size
        f.seek(size - len(MCAP_MAGIC))
        claims_complete = f.read() == MCAP_MAGIC
        pos, crc, header = len(MCAP_MAGIC), zlib.crc32(MCAP_MAGIC), None
        self._cut, self._data_crc_failed = False, False
        suspect = None          # start of the first record after a damaged one, till one proves
        while True:
            f.seek(pos)
            head = f.read(RECORD_HEAD)
            opcode, length = struct.unpack("<BQ", head) if len(head) == RECORD_HEAD else (0, 0)
            end = pos + RECORD_HEAD + length
            if len(head) < RECORD_HEAD or end > size:
                if header is None and claims_complete:
                    raise RecordingError(f"{self.path}: its MCAP header is damaged (its "
                                         "length runs past the end of the file): refused")
                if not claims_complete or pos >= size - len(MCAP_MAGIC):
                    self._cut = True
                    return
                self._damaged(Damage(suspect if suspect is not None else pos, size,
                                     "rest of the file", f"a record at byte {pos} states "
                                     f"{length} bytes, past the end of the file"), quiet=True)
                return
            body = f.read(length)
            try:
                if opcode not in DATA_OPCODES or (opcode == Opcode.HEADER) != (header is None):
                    raise Damaged(f"opcode {opcode:#04x} does not belong there")
                record = parse(opcode, body)
                inner = open_chunk(record) if opcode == Opcode.CHUNK else None
                proven = False
                if opcode == Opcode.HEADER:
                    header = record
                elif opcode == Opcode.CHUNK:
                    proven = record.uncompressed_crc != 0
                elif opcode == Opcode.ATTACHMENT:
                    check_attachment(body)
                    proven = int.from_bytes(body[-4:], "little") != 0
                elif opcode == Opcode.METADATA:
                    proven = check_metadata(record, header)
                elif opcode == Opcode.DATA_END:
                    proven = self._footer_points_at(end)
                if suspect is not None and not proven and opcode != Opcode.MESSAGE_INDEX:
                    raise Damaged("the record boundaries are lost after a damaged record")
                if proven:
                    suspect = None
            except Damaged as exc:
                if header is None:
                    raise RecordingError(f"{self.path}: its MCAP header is damaged ({exc}): "
                                         "refused") from None
                if suspect is not None:
                    self._damaged(Damage(suspect, size, "rest of the file", f"no record from "
                                         f"byte {suspect} on proves itself ({exc})"), quiet=True)
                    return
                self._damaged(Damage(pos, end, _kind(opcode), str(exc)), quiet=True)
                suspect = pos = end
                crc = zlib.crc32(body, zlib.crc32(head, crc))
                continue
            if opcode == Opcode.DATA_END:
                self._data_crc_failed = bool(record.data_section_crc) \
                    and record.data_section_crc != crc
                return
            crc = zlib.crc32(body, zlib.crc32(head, crc))
            yield pos, end, record, inner
            pos = end

    def _footer_points_at(self, summary_start: int) -> bool:
        """True when the file's footer puts the summary at ``summary_start`` (or has none and
        follows right there): a DataEnd found there is where the writer put it."""
        footer_at = self._size - len(MCAP_MAGIC) - FOOTER_SIZE
        try:
            opcode, body = read_record(self._file, footer_at, footer_at + FOOTER_SIZE)
            footer = parse(opcode, body) if opcode == Opcode.FOOTER else None
        except Damaged:
            return False
        return footer is not None and (footer.summary_start == summary_start
                                       or footer.summary_start == 0 and footer_at == summary_start)

    def _scan(self) -> Index:
        """The index of a file without a usable summary, from one streaming pass (no decoding);
        the damage found is reported at its end, with the time range it lost (between the good
        messages on either side)."""
        index = Index(profile=None, schemas={}, channels={}, counts={}, metadata={},
                      recovered=True)
        counts, last = index.counts, index.last_ns
        last_t, seen, waiting = None, 0, []      # waiting: damage without its upper bound

        def bound_new_damage() -> None:          # found before the record just read
            nonlocal seen
            for k in range(seen, len(self.damage)):
                self.damage[k] = replace(self.damage[k], t_lo=last_t)
                waiting.append(k)
            seen = len(self.damage)

        for start, end, record, inner in self._walk():
            bound_new_damage()
            index.records += 1
            for r in (inner if inner is not None else [record]):
                if isinstance(r, Message):
                    for k in waiting:
                        self.damage[k] = replace(self.damage[k], t_hi=r.log_time)
                    waiting.clear()
                    last_t = r.log_time
                    if r.channel_id not in index.channels:
                        self._orphan(r.channel_id)
                        continue
                    counts[r.channel_id] = counts.get(r.channel_id, 0) + 1
                    last[r.channel_id] = max(last.get(r.channel_id, 0), r.log_time)
                elif isinstance(r, Channel):
                    index.channels[r.id] = r
                elif isinstance(r, Schema):
                    index.schemas[r.id] = r
            if isinstance(record, Header):
                index.profile, index.library = record.profile, record.library
            elif isinstance(record, Attachment):
                index.attachments.append((start, end))
            elif isinstance(record, Metadata):
                index.metadata_records.append((record.name, dict(record.metadata)))
        bound_new_damage()
        index.complete = not self._cut
        index.metadata = dict(index.metadata_records)
        if index.profile is None:
            raise RecordingError(f"{self.path} was cut short inside its MCAP header: nothing "
                                 "to read")
        for d in self.damage:
            self._warn(d.line(self.path))
        if self._data_crc_failed and not self.damage:
            self._refuse_unplaced(False)
        return index

    # ------------------------------------------------------------------ public
    @property
    def recovered(self) -> bool:
        """True when read record by record (no valid summary: e.g. cut short by a kill)."""
        return self.index.recovered

    @property
    def cut_short(self) -> bool:
        """True when the file stops inside a record (it was cut short)."""
        return self.index.recovered and not self.index.complete

    def metadata(self, name: str = METADATA_NAME) -> dict[str, str]:
        """The key/values of the metadata record ``name``; RecordingError when absent."""
        if name not in self.index.metadata:
            where = (f" in the {self.index.records} complete records before the cut"
                     if self.cut_short else "")
            lost = " (it was damaged)" if any(d.kind == f"metadata record {name!r}"
                                              for d in self.damage) else ""
            raise RecordingError(f"{self.path} has no '{name}' metadata record{where}{lost}: "
                                 "not a readable recording of the twin node")
        return self.index.metadata[name]

    def cut_warning(self, topics: Iterable[str] | None = None, *, doing: str = "reading"
                    ) -> str | None:
        """One line for stderr when the file is read record by record, else None: how many
        complete messages (on ``topics``; all with None) up to which simulated time."""
        if not self.recovered:
            return None
        wanted = None if topics is None else set(topics)
        times = [t for cid, t in self.index.last_ns.items()
                 if cid in self.index.channels
                 and (wanted is None or self.index.channels[cid].topic in wanted)]
        what = ("was cut short (no summary)" if not self.index.complete else
                f"has no usable summary ({self._no_summary})" if self._no_summary else
                "was cut short after its data section (no summary)")
        upto = f" up to t = {max(times) * 1e-9:.6g} s" if times else ""
        return (f"warning: {self.path} {what}: {doing} the {self.index.message_count(wanted)} "
                f"complete messages{upto}, read record by record")

    def raw_messages(self, topics: Iterable[str] | None = None
                     ) -> Iterator[tuple[Channel, Message]]:
        """(channel, message) on ``topics`` (all with None), undecoded: in log-time order
        through the summary, else in file order; damaged parts skipped (see the module)."""
        for _, _, channel, message in self._located(topics):
            yield channel, message

    def _located(self, topics: Iterable[str] | None
                 ) -> Iterator[tuple[int, int, Channel, Message]]:
        """(start, end of the record that holds it, channel, message): raw_messages'."""
        channels = self.index.channels
        wanted = None if topics is None else {cid for cid, c in channels.items()
                                              if c.topic in set(topics)}
        if self._indexed is not None:
            for ci, message in self._indexed_messages(wanted):
                channel = channels.get(message.channel_id)
                if channel is None:
                    self._orphan(message.channel_id)
                    continue
                yield ci.chunk_start_offset, ci.chunk_start_offset + ci.chunk_length, \
                    channel, message
            return
        for start, end, record, inner in self._walk():
            for r in (inner if inner is not None else [record]):
                if isinstance(r, Message) and r.channel_id in channels \
                        and (wanted is None or r.channel_id in wanted):
                    yield start, end, channels[r.channel_id], r

    def _orphan(self, channel_id: int) -> None:
        """A message whose channel record is not there: skipped, said once per channel."""
        if channel_id not in self._orphans:
            self._warn(f"warning: {self.path}: messages on channel {channel_id} skipped: its "
                       "channel record was lost with a damaged part (or never written)")
        self._orphans[channel_id] = self._orphans.get(channel_id, 0) + 1

    def messages(self, topics: Iterable[str] | None = None
                 ) -> Iterator[tuple[Schema | None, Channel, Message, Any]]:
        """(schema, channel, message, decoded message), as :meth:`raw_messages` gives them; a
        message that does not decode is skipped as damage (its channel, its time)."""
        factory = DecoderFactory()
        decoders: dict[int, Any] = {}
        for start, end, channel, message in self._located(topics):
            schema = self.index.schemas.get(channel.schema_id)
            decoder = decoders.get(channel.id)
            if decoder is None:
                decoder = factory.decoder_for(channel.message_encoding, schema)
                if decoder is None:
                    raise RecordingError(f"{self.path}: topic {channel.topic} has no "
                                         "decodable schema")
                decoders[channel.id] = decoder
            try:
                decoded = decoder(message.data)
            except Exception as exc:   # whatever the CDR decoder raises on bytes it cannot read
                self._damaged(Damage(start, end, f"message on {channel.topic}",
                                     f"it does not decode ({type(exc).__name__}: {exc})",
                                     t_lo=message.log_time, t_hi=message.log_time,
                                     t_exact=True, channels=frozenset({channel.id})))
                continue
            yield schema, channel, message, decoded

    def attachments(self) -> Iterator[Attachment]:
        """Every attachment that passed its CRC, in file order."""
        for start, end in self.index.attachments:
            _, body = read_record(self._file, start, end)
            yield check_attachment(body)

    def close(self) -> None:
        """Close the file (again: nothing)."""
        if self._file is not None:
            self._file.close()
            self._file = None

    def __enter__(self) -> Recording:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _kind(opcode: int) -> str:
    """A damaged record's name in a warning."""
    try:
        return {Opcode.CHUNK: "chunk", Opcode.METADATA: "metadata record"}.get(
            opcode, f"{Opcode(opcode).name.lower().replace('_', ' ')} record")
    except ValueError:
        return "record"


def open_recording(path: str | Path) -> Recording:
    """Open a recording for reading (RecordingError when it cannot be read at all)."""
    return Recording(path)


__all__ = ["Damage", "Index", "MCAP_MAGIC", "Recording", "RecordingError", "mcap_file",
           "open_recording"]
