# SPDX-License-Identifier: MIT
"""The checks under every read of a recording (MCAP), one record at a time.

A record is taken whole by its stated length and parsed exactly: every field inside it, no
byte missing and none left over (so a damaged length cannot swallow the next record unseen). A
chunk is decompressed no further than its stated size and checked against its CRC, an
attachment against its own; the summary is checked against the footer's CRC and the data
section against DataEnd's, where the writer gave them (a CRC of 0 means none was written); a
metadata record that carries the recorder's ``crc32`` key (``ros/metadata_crc.py``) against
that. What fails raises :class:`Damaged` with the reason; the reader turns it into a
:class:`Damage`: the byte range, what was lost and when.
"""
from __future__ import annotations

import io
import struct
import zlib
from dataclasses import dataclass
from typing import IO, Any

import lz4.frame
import zstandard
from mcap.data_stream import ReadDataStream
from mcap.exceptions import McapError
from mcap.opcode import Opcode
from mcap.records import (
    Attachment,
    AttachmentIndex,
    Channel,
    Chunk,
    ChunkIndex,
    DataEnd,
    Footer,
    Header,
    Message,
    MessageIndex,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
    SummaryOffset,
)
from mcap.summary import Summary

from ..ros.metadata_crc import CRC_KEY, metadata_crc

MCAP_MAGIC = b"\x89MCAP0\r\n"     # the first and last 8 bytes of every complete MCAP file (spec)
RECORD_HEAD = 9                   # opcode (1 byte) and length (8 bytes) before every record
FOOTER_SIZE = RECORD_HEAD + 20    # summary start, summary offset start (8 each), CRC (4)
DATA_END_SIZE = RECORD_HEAD + 4
PIECE = 1 << 20                   # [bytes] decompressed and checksummed at a time

_PARSERS = {Opcode.HEADER: Header.read, Opcode.SCHEMA: Schema.read, Opcode.CHANNEL: Channel.read,
            Opcode.CHUNK: Chunk.read, Opcode.MESSAGE_INDEX: MessageIndex.read,
            Opcode.ATTACHMENT: Attachment.read, Opcode.METADATA: Metadata.read,
            Opcode.DATA_END: DataEnd.read, Opcode.FOOTER: Footer.read,
            Opcode.CHUNK_INDEX: ChunkIndex.read, Opcode.METADATA_INDEX: MetadataIndex.read,
            Opcode.ATTACHMENT_INDEX: AttachmentIndex.read, Opcode.STATISTICS: Statistics.read,
            Opcode.SUMMARY_OFFSET: SummaryOffset.read}
# what the data section (between the header and DataEnd) may hold; anything else there is damage
DATA_OPCODES = frozenset({Opcode.HEADER, Opcode.SCHEMA, Opcode.CHANNEL, Opcode.MESSAGE,
                          Opcode.CHUNK, Opcode.MESSAGE_INDEX, Opcode.ATTACHMENT,
                          Opcode.METADATA, Opcode.DATA_END})
# what a record's fields raise when its bytes are not what the writer wrote
_PARSE_ERRORS = (McapError, struct.error, UnicodeDecodeError, ValueError, OverflowError)


class Damaged(Exception):
    """A record that fails its checks; the message says which check and how."""


@dataclass(frozen=True)
class Damage:
    """A damaged part of a file, skipped by the reader: bytes [start, end), what it was
    ("chunk", "metadata record", "rest of the file", ...) and why; t_lo .. t_hi [ns] bound the
    log times of the messages lost (None: unknown; ``t_exact``: the chunk index's own range,
    else the good messages on either side); channels: the channel ids it may have held
    (None: unknown, any)."""
    start: int
    end: int
    kind: str
    why: str
    t_lo: int | None = None
    t_hi: int | None = None
    t_exact: bool = False
    channels: frozenset[int] | None = None

    def times(self) -> str:
        """The time range of what was lost, in words."""
        lo, hi = (None if t is None else f"{t * 1e-9:.6g} s" for t in (self.t_lo, self.t_hi))
        if self.t_exact:
            return f"messages at t = {lo} to {hi}"
        if lo is None and hi is None:
            return "no intact message on either side"
        if hi is None:
            return f"messages after t = {lo}"
        if lo is None:
            return f"messages before t = {hi}"
        return f"messages between t = {lo} and {hi}"

    def line(self, path: Any) -> str:
        """The warning on stderr."""
        return (f"warning: {path}: {self.kind} at bytes {self.start}-{self.end} "
                f"({self.times()}) is damaged: {self.why}; skipped")


class _Exact(ReadDataStream):
    """mcap's field reader that refuses a short read (mcap's returns the bytes there are)."""

    def read(self, length: int) -> bytes:
        data = super().read(length)
        if len(data) != length:
            raise Damaged(f"a field of {length} bytes runs past the end of the record")
        return data


def parse(opcode: int, body: bytes) -> Any:
    """The record of ``opcode`` from its body, every byte accounted for; Damaged if not."""
    stream = _Exact(io.BytesIO(body))
    try:
        if opcode == Opcode.MESSAGE:
            record = Message.read(stream, len(body))
        elif opcode in _PARSERS:
            record = _PARSERS[opcode](stream)
        else:
            raise Damaged(f"opcode {opcode:#04x} is not an MCAP record")
    except _PARSE_ERRORS as exc:
        raise Damaged(f"its fields do not parse ({type(exc).__name__}: {exc})") from None
    if stream.count != len(body):
        raise Damaged(f"{len(body) - stream.count} bytes left over after its fields")
    return record


def read_record(f: IO[bytes], start: int, end: int) -> tuple[int, bytes]:
    """(opcode, body) of the record at ``start`` that must end at ``end`` (as an index says)."""
    f.seek(start)
    head = f.read(RECORD_HEAD)
    if len(head) < RECORD_HEAD:
        raise Damaged("the file ends inside it")
    opcode, length = struct.unpack("<BQ", head)
    if start + RECORD_HEAD + length != end:
        raise Damaged(f"its length field says {length} bytes, its index {end - start - 9}")
    body = f.read(length)
    if len(body) != length:
        raise Damaged("the file ends inside it")
    return opcode, body


def _decompress(chunk: Chunk) -> bytes:
    """The chunk's records, decompressed no further than one byte past their stated size (a
    damaged size or stream then costs no more memory than the real data)."""
    limit = chunk.uncompressed_size + 1
    try:
        if chunk.compression == "":
            return chunk.data
        if chunk.compression == "zstd":
            stream = zstandard.ZstdDecompressor().stream_reader(io.BytesIO(chunk.data))
            pieces, got = [], 0
            while got < limit and (piece := stream.read(min(PIECE, limit - got))):
                pieces.append(piece)
                got += len(piece)
            return b"".join(pieces)
        if chunk.compression == "lz4":
            d = lz4.frame.LZ4FrameDecompressor()
            pieces = [d.decompress(chunk.data, max_length=min(PIECE, limit))]
            got = len(pieces[0])
            while got < limit and not d.eof and not d.needs_input:   # more output is there
                pieces.append(d.decompress(b"", max_length=min(PIECE, limit - got)))
                got += len(pieces[-1])
            return b"".join(pieces)
    except Exception as exc:  # whatever the decompressor raises on a damaged stream
        raise Damaged(f"it does not decompress ({chunk.compression}: "
                      f"{type(exc).__name__}: {exc})") from None
    raise Damaged(f"unknown compression {chunk.compression!r} (allowed: zstd, lz4, none)")


def open_chunk(chunk: Chunk) -> list[Any]:
    """The schemas, channels and messages inside a chunk, after its checks; Damaged if one
    fails (the stated size, the CRC when the writer gave one, every record parsed exactly).
    Records of other opcodes inside a chunk are skipped, as the MCAP spec asks."""
    data = _decompress(chunk)
    if len(data) != chunk.uncompressed_size:
        more = "more than " if len(data) > chunk.uncompressed_size else ""
        raise Damaged(f"it decompresses to {more}{len(data)} bytes, not the "
                      f"{chunk.uncompressed_size} it states")
    if chunk.uncompressed_crc:
        crc = zlib.crc32(data)
        if crc != chunk.uncompressed_crc:
            raise Damaged(f"it fails its CRC (stated {chunk.uncompressed_crc:08x}, "
                          f"computed {crc:08x})")
    records, pos = [], 0
    while pos < len(data):
        if len(data) - pos < RECORD_HEAD:
            raise Damaged("its contents end inside a record header")
        opcode, length = struct.unpack_from("<BQ", data, pos)
        body = data[pos + RECORD_HEAD: pos + RECORD_HEAD + length]
        if len(body) != length:
            raise Damaged("a record inside it runs past its end")
        if opcode in (Opcode.SCHEMA, Opcode.CHANNEL, Opcode.MESSAGE):
            records.append(parse(opcode, body))
        pos += RECORD_HEAD + length
    return records


def check_attachment(body: bytes) -> Attachment:
    """The attachment of a record body, after its own CRC (mcap's reader skips it)."""
    record = parse(Opcode.ATTACHMENT, body)
    (stated,) = struct.unpack_from("<I", body, len(body) - 4)
    if stated and zlib.crc32(body[:-4]) != stated:
        raise Damaged(f"it fails its CRC (stated {stated:08x})")
    return record


def check_metadata(record: Metadata, header: Header) -> bool:
    """True when the record carries the recorder's ``crc32`` and it holds (the record and the
    header are intact), False when it carries none; Damaged when it does not hold."""
    stated = record.metadata.get(CRC_KEY)
    if stated is None:
        return False
    if stated != metadata_crc(header.profile, header.library, record.name, record.metadata):
        raise Damaged(f"its {CRC_KEY} {stated} does not match its contents and the file "
                      "header's")
    return True


def crc_of(f: IO[bytes], start: int, end: int, crc: int = 0) -> int:
    """CRC-32 of bytes [start, end) of the file, read a piece at a time."""
    f.seek(start)
    while start < end:
        piece = f.read(min(PIECE, end - start))
        if not piece:
            break
        crc = zlib.crc32(piece, crc)
        start += len(piece)
    return crc


@dataclass(frozen=True)
class Indexed:
    """A file's summary section, checked: the summary, where DataEnd starts and its CRC."""
    summary: Summary
    data_end: int
    data_crc: int


class NoSummary(Exception):
    """The summary cannot be used; the message says why (for a warning), empty when the file
    simply has none (it was cut short, or written without one)."""


def read_summary(f: IO[bytes], size: int) -> Indexed:
    """The summary of a complete file, after the footer's CRC; NoSummary when it cannot be
    used (the file is then read record by record)."""
    f.seek(max(0, size - len(MCAP_MAGIC)))
    if size < 2 * len(MCAP_MAGIC) + FOOTER_SIZE + DATA_END_SIZE or f.read() != MCAP_MAGIC:
        raise NoSummary("")                        # cut short: no closing magic
    footer_at = size - len(MCAP_MAGIC) - FOOTER_SIZE
    try:
        opcode, body = read_record(f, footer_at, footer_at + FOOTER_SIZE)
        if opcode != Opcode.FOOTER:
            raise Damaged(f"opcode {opcode:#04x}")
        footer = parse(opcode, body)
    except Damaged as exc:
        raise NoSummary(f"its footer is damaged ({exc})") from None
    if footer.summary_start == 0:
        raise NoSummary("it has no summary section")
    if not len(MCAP_MAGIC) + DATA_END_SIZE <= footer.summary_start <= footer_at:
        raise NoSummary(f"its footer puts the summary at byte {footer.summary_start}, "
                        f"outside the file's {size} bytes")
    if footer.summary_crc:
        crc = crc_of(f, footer.summary_start, footer_at)
        crc = zlib.crc32(struct.pack("<BQQQ", Opcode.FOOTER, 20, footer.summary_start,
                                     footer.summary_offset_start), crc)
        if crc != footer.summary_crc:
            raise NoSummary("its summary fails its CRC")
    summary = Summary()
    f.seek(footer.summary_start)
    try:
        pos = footer.summary_start
        while pos < footer_at:
            opcode, length = struct.unpack("<BQ", f.read(RECORD_HEAD))
            record = parse(opcode, f.read(length)) if pos + 9 + length <= footer_at else None
            if record is None:
                raise Damaged("a record runs past the footer")
            pos += RECORD_HEAD + length
            if isinstance(record, Schema):
                summary.schemas[record.id] = record
            elif isinstance(record, Channel):
                summary.channels[record.id] = record
            elif isinstance(record, Statistics):
                summary.statistics = record
            elif isinstance(record, ChunkIndex):
                summary.chunk_indexes.append(record)
            elif isinstance(record, AttachmentIndex):
                summary.attachment_indexes.append(record)
            elif isinstance(record, MetadataIndex):
                summary.metadata_indexes.append(record)
        opcode, body = read_record(f, footer.summary_start - DATA_END_SIZE, footer.summary_start)
        if opcode != Opcode.DATA_END:
            raise Damaged("no DataEnd record before it")
        data_end = parse(opcode, body)
    except (Damaged, struct.error) as exc:
        raise NoSummary(f"its summary section does not parse ({exc})") from None
    return Indexed(summary=summary, data_end=footer.summary_start - DATA_END_SIZE,
                   data_crc=data_end.data_section_crc)
