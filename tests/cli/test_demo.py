# SPDX-License-Identifier: MIT
"""``sawtooth-twin demo`` (what ``make run`` and ``make run-live`` run): the twin and a shaker
commander as two ROS 2 programs, here streaming live to a headless rerun server as well; the
live view holds every frame the recording holds, and the summary names the files and the
commands."""
from __future__ import annotations

import pytest

from sawtooth_twin.cli import main
from sawtooth_twin.recording.reader import Recording
from sawtooth_twin.viz.server import serve
from tests.support import read_rrd

pytestmark = pytest.mark.ros


def test_the_demo_records_converts_and_streams_live(tmp_path, capsys):
    with serve(tmp_path / "live.rrd") as server:
        assert main(["demo", "--duration", "3", "--out", str(tmp_path / "runs"),
                     "--namespace", "/demo", "--rerun", server.url]) == 0
    out = capsys.readouterr().out
    mcaps = list((tmp_path / "runs").glob("twin-*.mcap"))
    assert len(mcaps) == 1 and mcaps[0].with_suffix(".rrd").is_file()
    assert f"live       streamed to {server.url}" in out
    assert "commands received: amplitude" in out and "drift " in out
    with Recording(mcaps[0]) as rec:
        frames = sorted(m.log_time for _, _, m, _ in rec.messages(["/demo/particles/cloud"]))
    live = sorted(t for t, _ in read_rrd(tmp_path / "live.rrd")["/spheres"])
    assert live == frames and len(frames) == 90
