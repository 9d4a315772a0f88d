# SPDX-License-Identifier: MIT
"""The recorder when the disk refuses: a file whose writes run out of space partway, one that
fails with EIO while the summary is written, a folder removed under a running recording, a
disk full before the header. Each time the recorder stops once with one error that names the
file, the cause, the messages kept and the command that makes the file whole; what it keeps is
read back by mcap's own stream reader, and ``sawtooth-twin recover`` makes it whole."""
from __future__ import annotations

import errno
import os
import shutil
from pathlib import Path

import pytest
from rclpy.qos import QoSProfile
from std_msgs.msg import Float64

from sawtooth_twin.cli import main
from sawtooth_twin.ros.recorder import McapRecorder, RecordingFailed
from tests.support import kept_values

TOPIC = "/twin/drift"


class FailingDisk:
    """A raw file that takes ``capacity`` bytes in all, then raises OSError(``code``): a write
    that crosses the limit writes what fits first, as a full disk does."""

    def __init__(self, raw, capacity: int, code: int = errno.ENOSPC) -> None:
        self.raw, self.capacity, self.code = raw, capacity, code
        self.written, self.partial = 0, False

    def write(self, data) -> int:
        room = self.capacity - self.written
        if room <= 0:
            raise OSError(self.code, os.strerror(self.code))
        n = self.raw.write(bytes(data[:room]))
        self.written += n
        self.partial = self.partial or n < len(data)
        return n

    def fileno(self) -> int:
        return self.raw.fileno()

    def close(self) -> None:
        self.raw.close()


def opener(disks: list, capacity: int, code: int = errno.ENOSPC):
    def open_file(path: Path, mode: str):
        disks.append(FailingDisk(open(path, mode, buffering=0), capacity, code))
        return disks[-1]
    return open_file


def test_a_full_disk_partway_stops_the_recorder_once_and_keeps_the_complete_chunks(
        tmp_path, capsys):
    path, disks = tmp_path / "full.mcap", []
    rec = McapRecorder(path, chunk_size=2048, flush_interval=3600.0,
                       open_file=opener(disks, capacity=20_000))
    rec.add_topic(TOPIC, Float64, QoSProfile(depth=10))
    raised = []
    for i in range(100_000):
        try:
            rec.write(TOPIC, Float64(data=float(i)), log_time_ns=i * 1_000_000)
        except RecordingFailed as exc:
            raised.append((i, exc))
            break
    assert len(raised) == 1 and disks[0].partial        # the limit fell inside a write
    i, failure = raised[0]
    assert rec.closed and rec.failure is failure and failure.cause.errno == errno.ENOSPC
    line = str(failure)
    assert str(path) in line and "No space left on device (ENOSPC)" in line
    assert f"keeps the {failure.kept} messages" in line
    assert f"make it whole with: sawtooth-twin recover {path}" in line
    values, clean_end = kept_values(path)
    assert clean_end and path.stat().st_size < 20_000     # cut back to the last whole record
    assert values == [float(k) for k in range(failure.kept)] and 0 < failure.kept <= i + 1
    assert rec.flushed_count == failure.kept
    assert f"t = {(failure.kept - 1) * 1e-3:.6g} s" in line
    with pytest.raises(RuntimeError, match="closed"):  # stopped: no second error, no writes
        rec.write(TOPIC, Float64(data=0.0), log_time_ns=i * 1_000_000)
    rec.close()

    assert main(["recover", str(path)]) == 0          # the command it names makes it whole
    out = capsys.readouterr().out
    assert f"recovered {failure.kept} messages" in out
    values, _ = kept_values(path.with_name("full.recovered.mcap"))
    assert values == [float(k) for k in range(failure.kept)]


def test_an_io_error_while_closing_keeps_every_chunk(tmp_path):
    """EIO while the last chunk and the summary are written: the chunks before stay."""
    path, disks = tmp_path / "eio.mcap", []
    rec = McapRecorder(path, chunk_size=1024, flush_interval=3600.0,
                       open_file=opener(disks, capacity=10**9, code=errno.EIO))
    rec.add_topic(TOPIC, Float64, QoSProfile(depth=10))
    for i in range(300):
        rec.write(TOPIC, Float64(data=float(i)), log_time_ns=i)
    kept = rec.flushed_count
    assert 0 < kept < 300
    disks[0].capacity = disks[0].written + 5            # the device fails now
    with pytest.raises(RecordingFailed, match=r"Input/output error \(EIO\)") as info:
        rec.close()
    assert info.value.kept == kept and rec.closed
    rec.close()                                         # a second close does nothing
    values, clean_end = kept_values(path)
    assert clean_end and values == [float(k) for k in range(kept)]


def test_a_removed_folder_stops_the_recording_with_nothing_to_recover(tmp_path):
    """Writes to a removed file succeed (the inode lives on till close) and would be lost at
    close: the recorder finds it at its next flush and says so."""
    folder = tmp_path / "runs"
    folder.mkdir()
    rec = McapRecorder(folder / "gone.mcap", flush_interval=0.0)
    rec.add_topic(TOPIC, Float64, QoSProfile(depth=10))
    rec.write(TOPIC, Float64(data=1.0), log_time_ns=1)
    shutil.rmtree(folder)
    with pytest.raises(RecordingFailed, match="removed while it was written") as info:
        rec.write(TOPIC, Float64(data=2.0), log_time_ns=2)
    assert "nothing to recover" in str(info.value) and info.value.cause is None
    assert rec.closed and not folder.exists()


def test_a_disk_full_before_the_header_refuses_to_start(tmp_path):
    path = tmp_path / "none.mcap"
    with pytest.raises(OSError, match=f"cannot start the recording {path}: No space") as info:
        McapRecorder(path, open_file=opener([], capacity=10))
    assert info.value.errno == errno.ENOSPC and not path.exists()
