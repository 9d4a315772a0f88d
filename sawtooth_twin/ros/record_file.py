# SPDX-License-Identifier: MIT
"""The file under a recording: what the mcap writer writes into, and what happens when the
disk refuses.

Each write goes to the operating system at once (no user-space buffer to lose on SIGKILL), and
the file counts what is complete in it: the bytes up to the end of the last write that went
through whole (the mcap writer writes whole records per call), and the messages in the chunks
written whole. When a write fails (ENOSPC, EIO, a quota, ...) or the file turns out to have
been removed while it was written, :meth:`RecordFile.give_up` cuts the file back to its last
complete record, closes it and says what was lost and kept: a :class:`RecordingFailed`, which
the recorder raises once. What stays is a recording cut short, which ``sawtooth-twin recover``
makes whole.
"""
from __future__ import annotations

import errno
import os
from pathlib import Path
from typing import BinaryIO, Callable

CHUNK_OPCODE = 0x06   # MCAP's chunk record; mcap's writer hands each chunk to write() alone
RECORDING_FAILED = 3  # exit status of twin_node when its recording stopped on a write error
Opener = Callable[[Path, str], BinaryIO]


def open_unbuffered(path: Path, mode: str) -> BinaryIO:
    """The default opener: a raw, unbuffered binary file."""
    return open(path, mode, buffering=0)


class RecordingFailed(Exception):
    """A recording stopped by a write error. ``path``; ``cause`` (the OSError, or None when the
    file was removed); ``kept``: messages in the complete chunks left in the file;
    ``kept_until_ns``: the last one's log time (None: none kept). ``str()`` is the one line
    to log: the file, the cause, what is kept and the command that makes the file whole."""

    def __init__(self, path: Path, cause: OSError | None, kept: int,
                 kept_until_ns: int | None) -> None:
        self.path, self.cause, self.kept, self.kept_until_ns = path, cause, kept, kept_until_ns
        super().__init__(self.describe())

    @property
    def reason(self) -> str:
        """Why, in a few words: 'No space left on device (ENOSPC)', or that it was removed."""
        if self.cause is None:
            return "the file was removed while it was written"
        code = self.cause.errno
        name = errno.errorcode.get(code, "") if code is not None else ""
        text = self.cause.strerror or str(self.cause) or type(self.cause).__name__
        return f"{text} ({name})" if name else text

    def describe(self) -> str:
        """The one line of the node's ERROR log."""
        if self.cause is None:
            return (f"recording to {self.path} stopped: {self.reason}; its {self.kept} "
                    "messages went with it (nothing to recover); the twin runs on")
        until = ("" if self.kept_until_ns is None
                 else f" (up to t = {self.kept_until_ns * 1e-9:.6g} s)")
        return (f"recording to {self.path} stopped: {self.reason}; the file keeps the "
                f"{self.kept} messages of its complete chunks{until}; make it whole with: "
                f"sawtooth-twin recover {self.path}")


class RecordFile:
    """The mcap writer's stream: writes go straight to ``raw``; the position is counted, not
    asked of the OS. ``complete``: bytes up to the end of the last whole write; ``kept`` and
    ``kept_until_ns``: messages (and the last one's log time) in chunks written whole, counted
    from what the recorder announces with :meth:`handing` before each message."""

    def __init__(self, path: Path, raw: BinaryIO) -> None:
        self.path = path
        self._raw = raw
        self._pos = 0
        self.complete = 0
        self._handed, self._handed_last = 0, None
        self.kept, self.kept_until_ns = 0, None

    def handing(self, log_time_ns: int) -> None:
        """A message is about to go to the writer (into the chunk in progress)."""
        self._handed += 1
        self._handed_last = log_time_ns

    def write(self, data) -> int:
        """Write all of ``data`` (OSError as the OS raises it, after a partial write too)."""
        view = memoryview(data)
        is_chunk = len(view) > 0 and view[0] == CHUNK_OPCODE
        while view:
            n = self._raw.write(view)
            if not n:   # a regular file writes something or raises; never spin
                raise OSError(errno.EIO, "the file took no bytes")
            self._pos += n
            view = view[n:]
        self.complete = self._pos
        if is_chunk:   # it holds every message handed so far
            self.kept, self.kept_until_ns = self._handed, self._handed_last
        return len(data)

    def tell(self) -> int:
        """Bytes written so far (the mcap writer's offsets)."""
        return self._pos

    def flush(self) -> None:
        """Nothing: every write has gone to the OS already."""

    def removed(self) -> bool:
        """True when the file has no name left (it, or its folder, was removed): what is
        written would go with it at close."""
        try:
            return os.fstat(self._raw.fileno()).st_nlink == 0
        except OSError:
            return False

    def close(self) -> None:
        """Close the file (after a complete recording)."""
        self._raw.close()

    def give_up(self, cause: OSError | None) -> RecordingFailed:
        """Stop: cut the file back to its last complete record (a partial one would read as a
        cut anyway, but a clean end is easier to trust), close it, and say what is kept."""
        try:
            if cause is not None:
                os.ftruncate(self._raw.fileno(), self.complete)
        except OSError:
            pass   # e.g. the device is gone: a reader stops at the partial record instead
        try:
            self._raw.close()
        except OSError:
            pass   # closing flushes nothing here (unbuffered); the error was reported
        return RecordingFailed(self.path, cause, self.kept, self.kept_until_ns)
