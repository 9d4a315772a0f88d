# SPDX-License-Identifier: MIT
"""A recording cut short by SIGKILL of a recording twin_node: ``recover`` makes it a complete,
indexed MCAP (read back by mcap's indexed reader and by the independent ``rosbags`` library),
and every command that reads a recording reads a cut-short one the same way (its complete
chunks, with a warning) or refuses it in one line, never with a traceback."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory

from sawtooth_twin.cli import main
from sawtooth_twin.recording.verify import reproduce
from tests.support import ROOT

pytestmark = pytest.mark.ros  # nodes on a real ROS 2 graph


def cli(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "sawtooth_twin.cli", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=timeout, env=dict(os.environ))


@pytest.fixture(scope="module")
def killed(tmp_path_factory) -> Path:
    """A recording of twin_node (as fast as it can, so it has many chunks) cut by SIGKILL."""
    mcap = tmp_path_factory.mktemp("killed") / "run.mcap"
    p = subprocess.Popen([sys.executable, "-m", "sawtooth_twin.ros.node", "--ros-args", "-r",
                          "__ns:=/killed", "-p", "real_time_factor:=0", "-p",
                          f"record:={mcap}"], cwd=ROOT, env=dict(os.environ),
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    end = time.monotonic() + 120
    while (not mcap.exists() or mcap.stat().st_size < 400_000) and time.monotonic() < end:
        assert p.poll() is None, p.communicate()[0]
        time.sleep(0.2)
    p.send_signal(signal.SIGKILL)
    p.communicate(timeout=30)
    assert p.returncode == -signal.SIGKILL
    return mcap


def streamed(path: Path) -> tuple[list[tuple], bool]:
    """(topic, log time, publish time, sequence, bytes) of every complete message, file
    order, read by mcap's own stream reader (CRCs checked; it stops at the cut with an error);
    and whether the file was cut."""
    channels, out = {}, []
    with open(path, "rb") as f:
        try:
            for r in StreamReader(f, validate_crcs=True).records:
                if isinstance(r, Message):
                    out.append((channels[r.channel_id], r.log_time, r.publish_time, r.sequence,
                                r.data))
                elif isinstance(r, Channel):
                    channels[r.id] = r.topic
        except McapError:          # the incomplete record at the cut (EndOfFile)
            return out, True
    return out, False


def test_recover_makes_a_killed_recording_complete_and_indexed(killed, tmp_path):
    """Row 7 of issue 11."""
    with open(killed, "rb") as fh:  # really cut short: no summary, no closing magic
        fh.seek(-8, os.SEEK_END)
        assert fh.read() != b"\x89MCAP0\r\n"
    complete, cut = streamed(killed)
    assert cut and len(complete) > 100

    fixed = tmp_path / "fixed.mcap"
    proc = cli("recover", str(killed), "--out", str(fixed))
    assert proc.returncode == 0, proc.stderr
    assert "cut short" in proc.stderr and "Traceback" not in proc.stderr
    assert f"recovered {len(complete)} messages" in proc.stdout

    # mcap's indexed reader: summary, statistics, chunk indexes; every message, unchanged
    with open(fixed, "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert summary.statistics.message_count == len(complete)
        assert summary.chunk_indexes
        assert reader.get_header().profile == "ros2"
        meta = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        assert "scene_yaml" in meta["sawtooth_twin"]
        got = sorted((c.topic, m.log_time, m.publish_time, m.sequence, m.data)
                     for _, c, m in reader.iter_messages())
        assert got == sorted(complete)
        qos = {c.topic: c.metadata for c in summary.channels.values()}
        assert "offered_qos_profiles" in qos["/killed/particles"]
        poses = [d for _, _, _, d in reader.iter_decoded_messages(topics=["/killed/particles"])]
        assert len(poses[0].poses) == 126
    # and the recovered file re-runs through the engine exactly (commands, poses)
    c = reproduce(fixed)
    assert not c.recovered and c.frames > 10 and c.max_difference == 0.0

    # an independent rosbag2 reader opens it (it refused the killed file)
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore
    store = get_typestore(Stores.ROS2_JAZZY)
    with pytest.raises(Exception, match="magic"):
        with AnyReader([killed], default_typestore=store):
            pass
    with AnyReader([fixed], default_typestore=store) as bag:
        assert bag.message_count == len(complete)
        conns = [x for x in bag.connections if x.topic == "/killed/particles"]
        msgs = [bag.deserialize(raw, conn.msgtype) for conn, _, raw in bag.messages(conns)]
        assert len(msgs) == len(poses) and len(msgs[-1].poses) == 126
        assert msgs[-1].header.frame_id == "channel"

    # refusals in one line, nothing written: the output exists, is the input, or its folder
    for args, words in (((str(killed), "--out", str(fixed)), "exists"),
                        ((str(killed), "--out", str(killed)), "is the input"),
                        ((str(killed), "--out", str(tmp_path / "no" / "x.mcap")),
                         "no directory")):
        assert main(["recover", *args]) == 2
    assert not (tmp_path / "no").exists()


def test_every_reader_reads_a_cut_recording_or_refuses_it_in_one_line(killed, tmp_path, capsys):
    """Row 8: verify, replay and recover on the killed recording and on its first 5,000
    bytes (``head -c 5000``): the complete chunks with a warning, or one line and status 2."""
    head = tmp_path / "cut.mcap"
    head.write_bytes(killed.read_bytes()[:5000])
    proc = cli("verify", str(head))  # as the issue typed it, in a process of its own
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "cut short" in proc.stderr

    complete, _ = streamed(killed)
    frames = sum(t == "/killed/particles" for t, *_ in complete)
    assert main(["verify", str(killed)]) == 0
    out, err = capsys.readouterr()
    assert "cut short" in err and "warning" in err
    assert out.startswith(f"{frames} frames") and "largest position difference 0 m" in out

    assert main(["replay", str(killed), "--rrd", str(tmp_path / "k.rrd"), "--quiet"]) == 0
    out, err = capsys.readouterr()
    clouds = sum(t == "/killed/particles/cloud" for t, *_ in complete)
    assert "cut short" in err and f"replayed {clouds} frames" in out

    # the first 5,000 bytes: header and metadata, no complete chunk
    for command in (["verify", str(head)],
                    ["replay", str(head), "--rrd", str(tmp_path / "x.rrd"), "--quiet"],
                    ["recover", str(head), "--out", str(tmp_path / "r.mcap")]):
        assert main(command) == 2
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1 and str(head) in err, (command, err)
        assert "cut short" in err and "Traceback" not in err
    assert not (tmp_path / "r.mcap").exists() and not (tmp_path / "x.rrd").exists()
