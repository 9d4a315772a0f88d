# SPDX-License-Identifier: MIT
"""Damaged recordings. Targeted: a chunk damaged (through the summary and in a file cut short)
is skipped, named by its bytes and times and counted, ``verify`` stops where a command may be
lost and goes on where the chunk index shows none; damage outside every chunk is read past only
where every record used carries its own check. And a seeded fuzz: one short real recording of
the twin node (a command in it),
240 damaged copies of it -- bit flips anywhere and in each kind of record, cuts, zeroed and
duplicated ranges, forged record lengths -- each through ``replay``, ``verify`` and
``recover`` (their CLI entry, in this process, output captured): every run ends with status 0
or 2 within a time limit and without an exception, ``verify`` never reports a damaged file as
the engine's difference (status 1), and no message read differs from one the node wrote --
neither what the shared reader yields nor what ``recover`` writes (read back by mcap's own
reader) -- and every message missing is announced by a warning."""
from __future__ import annotations

import io
import signal
import struct
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
import rclpy
import yaml
from mcap.data_stream import ReadDataStream
from mcap.reader import make_reader
from mcap.records import Chunk, Message
from mcap.stream_reader import breakup_chunk
from mcap.writer import Writer
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter

from sawtooth_twin.cli import main
from sawtooth_twin.recording.reader import Recording, RecordingError
from sawtooth_twin.ros.node import TwinNode
from tests.support import ROOT

pytestmark = pytest.mark.ros  # the recording is made by a twin node on a real ROS 2 graph

SEED = 20261224
RUN_LIMIT = 120.0   # [s wall] a run that takes longer hangs: a failure (not a speed check)
MAGIC = b"\x89MCAP0\r\n"


@pytest.fixture(scope="module")
def original(tmp_path_factory) -> Path:
    """A twin node's recording: the standard scene cut to 2 cells (25 spheres, so that each
    verify re-runs little), 0.3 s at 300 frames/s as fast as it can (several chunks), a
    frequency change at 0.1 s (recorded as a command)."""
    folder = tmp_path_factory.mktemp("fuzz")
    scene = yaml.safe_load((ROOT / "config" / "scenes" / "standard.yaml").read_text())
    scene["channel"]["cells"] = 2
    (folder / "small.yaml").write_text(yaml.safe_dump(scene))
    path = folder / "original.mcap"
    ctx = Context()
    rclpy.init(context=ctx)
    try:
        twin = TwinNode(namespace="/fuzz", context=ctx, parameter_overrides=[
            Parameter("scene", value=str(folder / "small.yaml")),
            Parameter("real_time_factor", value=0.0), Parameter("publish_rate", value=300.0),
            Parameter("duration", value=0.3), Parameter("record", value=str(path))])
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(twin)
        while twin.twin.time < 0.1:
            ex.spin_once(timeout_sec=0.01)
        assert twin.set_parameters([Parameter("frequency", value=6.0)])[0].successful
        end = time.monotonic() + 300
        while not twin.finished.done():
            assert time.monotonic() < end, "the twin did not reach its duration"
            ex.spin_once(timeout_sec=0.01)
        ex.remove_node(twin)
        twin.destroy_node()
        ex.shutdown()
    finally:
        rclpy.try_shutdown(context=ctx)
    return path


def message_key(channel_topic: str, m) -> tuple:
    return channel_topic, m.log_time, m.publish_time, m.sequence, bytes(m.data)


def contents(path: Path) -> tuple[list, dict[int, str], set[tuple]]:
    """(chunk indexes, channel id -> topic, every message as a key) of an intact file, read by
    mcap's own indexed reader."""
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        keys = {message_key(c.topic, m) for _, c, m in reader.iter_messages()}
    return summary.chunk_indexes, {c.id: c.topic for c in summary.channels.values()}, keys


def in_chunk(data: bytes, ci, topic: dict[int, str]) -> set[tuple]:
    """The messages of one chunk of an intact file, opened by mcap's own code."""
    body = data[ci.chunk_start_offset + 9: ci.chunk_start_offset + ci.chunk_length]
    chunk = Chunk.read(ReadDataStream(io.BytesIO(body)))
    return {message_key(topic[r.channel_id], r) for r in breakup_chunk(chunk, validate_crc=True)
            if isinstance(r, Message)}


def flipped(data: bytes, at: int) -> bytes:
    buf = bytearray(data)
    buf[at] ^= 0x10
    return bytes(buf)


def seconds(ns: int) -> str:
    return f"{ns * 1e-9:.6g} s"


def run(capsys, *command: str) -> tuple[int, str, str]:
    status = main(list(command))
    out, err = capsys.readouterr()
    return status, out, err


def test_a_damaged_chunk_is_skipped_named_and_counted(original, tmp_path, capsys):
    """Through the summary: the chunk holding the command, then a later one without any."""
    data = original.read_bytes()
    chunks, topic, truth = contents(original)
    poses = sorted(k[1] for k in truth if k[0] == "/fuzz/particles")
    clouds = sum(k[0] == "/fuzz/particles/cloud" for k in truth)
    commands = {i for i, t in topic.items() if t.endswith("/shaker/frequency")}
    with_command = next(c for c in chunks if commands & set(c.message_index_offsets))
    without = next(c for c in chunks if c.message_start_time > with_command.message_end_time
                   and not commands & set(c.message_index_offsets))
    path, fixed = tmp_path / "damaged.mcap", tmp_path / "fixed.mcap"
    for ci in (with_command, without):
        path.write_bytes(flipped(data, ci.chunk_start_offset + ci.chunk_length // 2))
        lost = in_chunk(data, ci, topic)
        named = (f"chunk at bytes {ci.chunk_start_offset}-{ci.chunk_start_offset + ci.chunk_length}"
                 f" (messages at t = {seconds(ci.message_start_time)} to "
                 f"{seconds(ci.message_end_time)}) is damaged: it ")
        status, out, err = run(capsys, "verify", str(path))
        assert status == 0 and err.count("warning") == 1 and named in err, err
        assert "1 damaged part skipped" in out and "difference 0 m" in out, out
        if ci is with_command:    # no frame can be re-run past a lost command
            assert f"compared up to t = {seconds(ci.message_start_time)}" in out
            assert out.startswith(f"{sum(t < ci.message_start_time for t in poses)} frames")
        else:                     # the index shows no command in it: compared on past it
            assert "compared up to" not in out
            lost_poses = sum(k[0] == "/fuzz/particles" for k in lost)
            assert lost_poses and out.startswith(f"{len(poses) - lost_poses} frames, 1 commands")
        status, out, err = run(capsys, "replay", str(path), "--rrd", str(tmp_path / "d.rrd"),
                               "--quiet")
        lost_clouds = sum(k[0] == "/fuzz/particles/cloud" for k in lost)
        assert status == 0 and named in err
        assert f"replayed {clouds - lost_clouds} frames" in out and "1 damaged part" in out
        status, out, err = run(capsys, "recover", str(path), "--out", str(fixed), "--overwrite")
        assert status == 0 and named in err and "1 damaged part skipped" in out
        assert contents(fixed)[2] == truth - lost      # all the rest, unchanged
        status, out, err = run(capsys, "picture", str(path), "--png", str(tmp_path / "f.png"))
        assert status == 0 and named in err and "1 damaged part skipped" in out


def test_a_damaged_chunk_in_a_file_cut_short(original, tmp_path, capsys):
    """Read record by record: the time range is that of the good messages on either side."""
    data = original.read_bytes()
    chunks, topic, truth = contents(original)
    assert len(chunks) >= 4
    hit, last = chunks[1], chunks[-1]       # damaged; cut short inside the last chunk
    path = tmp_path / "cut.mcap"
    path.write_bytes(flipped(data, hit.chunk_start_offset + 100)[:last.chunk_start_offset + 50])
    before = in_chunk(data, chunks[0], topic)
    after = {k for c in chunks[2:-1] for k in in_chunk(data, c, topic)}
    named = (f"chunk at bytes {hit.chunk_start_offset}-{hit.chunk_start_offset + hit.chunk_length}"
             f" (messages between t = {seconds(max(k[1] for k in before))} and "
             f"{seconds(min(k[1] for k in after))}) is damaged")
    status, out, err = run(capsys, "recover", str(path), "--out", str(tmp_path / "f.mcap"))
    assert status == 0 and named in err and "cut short" in err, err
    assert contents(tmp_path / "f.mcap")[2] == before | after
    status, out, err = run(capsys, "verify", str(path))      # no index: a command may be lost
    assert status == 0 and named in err
    assert f"compared up to t = {seconds(max(k[1] for k in before))}" in out


def test_damage_outside_every_chunk(original, tmp_path, capsys):
    """A message index hit: the data section's CRC fails, every chunk and the metadata pass
    their own checks, so the file is read whole, with a warning. The same hit in a file whose
    metadata carries no check of its own (another writer's) refuses the file in one line."""
    data = original.read_bytes()
    chunks, topic, truth = contents(original)
    index_at = next(o for o, op, _ in records_of(data) if op == 0x07)   # a MessageIndex
    path = tmp_path / "index.mcap"
    path.write_bytes(flipped(data, index_at + 20))
    with Recording(path, warn=(warnings := []).append) as rec:
        assert {message_key(c.topic, m) for c, m in rec.raw_messages()} == truth
    assert len(warnings) == 1 and "data section fails its CRC" in warnings[0]
    assert "reading on" in warnings[0] and not rec.damage

    other = tmp_path / "other.mcap"
    with open(other, "wb") as f:
        w = Writer(f, chunk_size=64, enable_data_crcs=True)
        w.start(profile="ros2", library="another writer")
        w.add_metadata("sawtooth_twin", {"radius": "0.006"})
        ch = w.register_channel("/x", "cdr", w.register_schema("std_msgs/msg/Float64",
                                                               "ros2msg", b"float64 data"))
        for k in range(5):
            w.add_message(ch, log_time=k, data=bytes(12), publish_time=k)
        w.finish()
    data = other.read_bytes()
    index_at = next(o for o, op, _ in records_of(data) if op == 0x07)
    other.write_bytes(flipped(data, index_at + 12))
    status, out, err = run(capsys, "recover", str(other), "--out", str(tmp_path / "o.mcap"))
    assert status == 2 and len(err.strip().splitlines()) == 1
    assert "data section fails its CRC" in err and "refused" in err


def records_of(data: bytes) -> list[tuple[int, int, int]]:
    """(offset, opcode, length) of every top-level record of an intact MCAP file."""
    out, pos = [], len(MAGIC)
    while pos < len(data) - len(MAGIC):
        opcode, length = struct.unpack_from("<BQ", data, pos)
        out.append((pos, opcode, length))
        pos += 9 + length
    assert pos == len(data) - len(MAGIC)
    return out


def damaged_copies(data: bytes, rng: np.random.Generator) -> list[tuple[str, bytes]]:
    """(what was done, the damaged bytes): 240 copies, drawn from ``rng``."""
    records = records_of(data)
    n = len(data)
    out = []

    def flip(buf: bytearray, at: int) -> None:
        buf[at] ^= 1 << int(rng.integers(8))

    for _ in range(50):                                  # one bit anywhere
        buf, at = bytearray(data), int(rng.integers(n))
        flip(buf, at)
        out.append((f"flip at {at}", bytes(buf)))
    for _ in range(20):                                  # several bits anywhere
        buf = bytearray(data)
        ats = sorted(int(a) for a in rng.integers(n, size=int(rng.integers(2, 9))))
        for at in ats:
            flip(buf, at)
        out.append((f"flips at {ats}", bytes(buf)))
    for opcode in sorted({op for _, op, _ in records}):  # one bit in each kind of record
        mine = [(o, ln) for o, op, ln in records if op == opcode]
        for _ in range(5):
            o, ln = mine[int(rng.integers(len(mine)))]
            buf, at = bytearray(data), o + int(rng.integers(9 + ln))
            flip(buf, at)
            out.append((f"flip at {at} in a record of opcode {opcode:#04x}", bytes(buf)))
    for _ in range(30):                                  # cut
        at = int(rng.integers(n))
        out.append((f"cut at {at}", data[:at]))
    for _ in range(30):                                  # a zeroed range
        at, size = int(rng.integers(n)), int(rng.integers(1, 4097))
        out.append((f"zeroed {at}+{size}", data[:at] + bytes(min(size, n - at))
                    + data[at + size:]))
    for _ in range(30):                                  # a range written twice
        at, size = int(rng.integers(n)), int(rng.integers(1, 4097))
        out.append((f"duplicated {at}+{size}", data[:at + size] + data[at:at + size]
                    + data[at + size:]))
    while len(out) < 240:                                # a forged record length
        o, opcode, length = records[int(rng.integers(len(records)))]
        forged = int(rng.choice([length - 1, length + 1, length // 2, length * 2,
                                 int(rng.integers(1 << 16)), 2 ** 63 + length]))
        buf = bytearray(data)
        struct.pack_into("<Q", buf, o + 1, max(forged, 0) % 2 ** 64)
        out.append((f"length {length} -> {forged} of opcode {opcode:#04x} at {o}", bytes(buf)))
    return out


@contextmanager
def time_limit(seconds: float):
    """Raise TimeoutError in this (the main) thread after ``seconds`` of wall time."""
    def alarm(signum, frame):
        raise TimeoutError(f"still running after {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def test_damaged_recordings_are_read_only_as_far_as_they_are_intact(original, tmp_path,
                                                                      capsys):
    data = original.read_bytes()
    with open(original, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        truth = {message_key(c.topic, m) for _, c, m in reader.iter_messages()}
    assert len(summary.chunk_indexes) >= 4     # enough chunks to lose some and keep others
    assert main(["verify", str(original)]) == 0
    out = capsys.readouterr().out
    assert "1 commands" in out and "difference 0 m" in out, out
    frames = int(out.split()[0])

    copies = damaged_copies(data, np.random.default_rng(SEED))
    assert len(copies) >= 200
    failures, statuses, started = [], {}, time.monotonic()
    path, rrd, fixed = tmp_path / "copy.mcap", tmp_path / "copy.rrd", tmp_path / "fixed.mcap"
    for what, damaged in copies:
        path.write_bytes(damaged)

        def fail(why: str) -> None:
            failures.append(f"{what}: {why}")

        # what the shared reader yields: only messages the node wrote; a loss is announced
        warnings: list[str] = []
        try:
            with time_limit(RUN_LIMIT), Recording(path, warn=warnings.append) as rec:
                got = [message_key(c.topic, m) for c, m in rec.raw_messages()]
                announced = warnings or rec.cut_warning() is not None
        except RecordingError:
            got, announced = [], True
        except BaseException as exc:     # an exception is what a user would see as a traceback
            fail(f"reader: {type(exc).__name__}: {exc}")
            continue
        if not set(got) <= truth:
            fail(f"the reader yields {len(set(got) - truth)} messages the node never wrote")
        if len(set(got)) < len(truth) and not announced:
            fail(f"the reader lost {len(truth) - len(set(got))} messages without a warning")

        for command in (["replay", str(path), "--rrd", str(rrd), "--quiet"], ["verify", str(path)],
                        ["recover", str(path), "--out", str(fixed), "--overwrite"]):
            try:
                with time_limit(RUN_LIMIT):
                    status = main(command)
            except BaseException as exc:
                status = f"{type(exc).__name__}: {exc}"
            out, err = capsys.readouterr()
            statuses[command[0], status] = statuses.get((command[0], status), 0) + 1
            if status not in (0, 2):
                fail(f"{command[0]} ended with {status!r}: {(out + err).strip()[-400:]}")
            elif "Traceback" in out + err:
                fail(f"{command[0]} printed a traceback")
            elif status == 2 and len([x for x in err.splitlines()
                                      if not x.startswith("warning:")]) != 1:
                fail(f"{command[0]} refused in more than one line: {err!r}")
            elif command[0] == "verify" and status == 0:
                compared = int(out.split()[0])
                if compared < frames and "warning" not in err:
                    fail(f"verify compared {compared} of {frames} frames without a warning")
            elif command[0] == "recover" and status == 0:
                with open(fixed, "rb") as f:
                    written = [message_key(c.topic, m)
                               for _, c, m in make_reader(f).iter_messages()]
                if not set(written) <= truth or len(written) != len(set(written)):
                    fail("recover wrote messages the node never wrote, or one twice")
                if len(written) < len(truth) and "warning" not in err:
                    fail(f"recover lost {len(truth) - len(written)} messages without a warning")
    elapsed = time.monotonic() - started
    print(f"{len(copies)} damaged copies x (reader, replay, verify, recover) in {elapsed:.0f} s;"
          f" statuses: {dict(sorted(statuses.items(), key=str))}")
    assert not failures, f"{len(failures)} failures:\n" + "\n".join(failures[:40])
    # the damage really reached the commands: some copies were refused, some read in part
    assert statuses.get(("verify", 2)) and statuses.get(("verify", 0))
    assert statuses.get(("recover", 0)) and statuses.get(("recover", 2))
