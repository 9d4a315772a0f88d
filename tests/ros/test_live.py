# SPDX-License-Identifier: MIT
"""The twin streaming live to rerun, as a lab would watch it: ``twin_node`` programs with
``rerun:=URL`` and a recording, a rerun server started here (headless, saving what it gets),
the test process sending shaker commands over the graph. The live .rrd, read back with
rerun's own reader, holds the same entities and values as the replay of the same run's MCAP;
a viewer killed mid-run leaves the twin running to its end, its drop count rising in
``/diagnostics``."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import rclpy
from rclpy.context import Context
from std_msgs.msg import Float64

import msg_adapters as ma
from sawtooth_twin.recording.reader import Recording
from sawtooth_twin.recording.replay import replay
from sawtooth_twin.ros.interface import TOPICS
from sawtooth_twin.viz.server import free_port, serve
from tests.support import ROOT, read_rrd

pytestmark = pytest.mark.ros


def twin(ns: str, url: str, mcap, duration: float, *,
         real_time_factor: float = 1.0) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "sawtooth_twin.ros.node", "--ros-args", "-r", f"__ns:={ns}",
         "-p", f"rerun:={url}", "-p", f"record:={mcap}", "-p", f"duration:={duration:g}",
         "-p", f"real_time_factor:={real_time_factor:g}", "-p", "rerun_velocities:=true"],
        cwd=ROOT, env=dict(os.environ), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
        text=True)


def finished(p: subprocess.Popen, timeout: float = 180) -> str:
    try:
        out = p.communicate(timeout=timeout)[0]
    except subprocess.TimeoutExpired:
        p.kill()
        out = p.communicate()[0]
        pytest.fail(f"twin_node did not end: {out}")
    assert p.returncode == 0 and "Traceback" not in out, out
    return out


def send_commands(ns: str, commands: list[tuple[str, float]], twin_proc) -> None:
    """Publish each (topic key, value) on the twin's command topic, once it listens."""
    ctx = Context()
    rclpy.init(context=ctx)
    try:
        node = rclpy.create_node("live_commander", namespace=ns, context=ctx)
        pubs = {k: node.create_publisher(TOPICS[k].type, TOPICS[k].name, TOPICS[k].qos)
                for k, _ in commands}
        give_up = time.monotonic() + 120
        while not all(p.get_subscription_count() for p in pubs.values()):
            assert twin_proc.poll() is None, twin_proc.communicate()[0]
            assert time.monotonic() < give_up, "the twin never subscribed to its commands"
            time.sleep(0.05)
        for key, value in commands:
            time.sleep(0.5)
            pubs[key].publish(Float64(data=value))
        time.sleep(0.5)   # reliable: let the last one be delivered before the node goes
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)


def statuses(mcap) -> list[tuple[int, ma.Status]]:
    """(stamp [ns], status) of every /diagnostics message in the recording."""
    with Recording(mcap) as rec:
        return [(m.log_time, s) for _, _, m, msg in rec.messages(["/diagnostics"])
                for s in ma.diagnostic_statuses(msg)]


def test_the_live_view_shows_what_the_replay_shows(tmp_path):
    mcap = tmp_path / "run.mcap"
    with serve(tmp_path / "live.rrd") as server:
        p = twin("/live", server.url, mcap, 4.0)
        send_commands("/live", [("amplitude", 0.006), ("frequency", 6.0)], p)
        out = finished(p)
    replay(mcap, rrd=tmp_path / "replay.rrd", velocities=True, progress=False)
    live, offline = read_rrd(tmp_path / "live.rrd"), read_rrd(tmp_path / "replay.rrd")
    assert "0 dropped" in out, out
    shown = {"/spheres", "/spheres/velocity", "/channel/walls", "/channel/cells", "/scene",
             "/diagnostics", "/plots/drift_speed", "/plots/amplitude", "/plots/frequency"}
    assert shown <= set(offline)
    assert set(live) == set(offline)
    for entity in sorted(shown):
        assert sorted(live[entity], key=repr) == sorted(offline[entity], key=repr), entity
    frames = [t for t, _ in live["/spheres"]]
    assert len(frames) == 120 and max(frames) == 4_000_000_000
    assert [c["Scalars:scalars"] for _, c in live["/plots/amplitude"]] == [[0.006]]


def test_a_viewer_gone_mid_run_leaves_the_twin_running_and_counts_the_drops(tmp_path):
    mcap = tmp_path / "run.mcap"
    with serve(tmp_path / "live.rrd") as server:
        p = twin("/gone", server.url, mcap, 8.0)
        saved, give_up = tmp_path / "live.rrd", time.monotonic() + 120
        while not saved.exists() or saved.stat().st_size < 100_000:  # the viewer has frames
            assert p.poll() is None and time.monotonic() < give_up
            time.sleep(0.1)
        server.stop(signal.SIGKILL)
        out = finished(p)
    found = [(t, s) for t, s in statuses(mcap) if s.name == "/gone/sawtooth_twin"]
    gone = [(t, s) for t, s in found if s.values.get("rerun_connected") == "False"]
    assert gone, [s.values for _, s in found]
    dropped = [int(s.values["rerun_frames_dropped"]) for _, s in gone]
    assert len(dropped) >= 3 and all(b > a for a, b in zip(dropped, dropped[1:])), dropped
    assert all(s.level == "WARN" and "not taking frames" in s.message for _, s in gone[1:])
    assert int(gone[0][1].values["rerun_frames_sent"]) > 0
    with Recording(mcap) as rec:   # every frame of the run was still published and recorded
        clouds = [m.log_time for _, _, m, _ in rec.messages(["/gone/particles/cloud"])]
    assert len(clouds) == 240 and clouds[-1] == 8_000_000_000
    assert np.all(np.diff(clouds) > 0)
    assert "rerun stream to" in out


def test_warnings_that_hold_together_are_reported_together(tmp_path):
    # Asked for far more than it can run, with no viewer at the URL: one status names both (a
    # twin falling behind real time on a loaded machine once hid the lost viewer).
    mcap = tmp_path / "run.mcap"
    finished(twin("/both", f"rerun+http://127.0.0.1:{free_port()}/proxy", mcap, 12.0,
                  real_time_factor=100))
    found = [s for _, s in statuses(mcap) if s.name == "/both/sawtooth_twin"]
    both = [s for s in found
            if "x real time, below the 100 asked" in s.message and "not taking frames" in s.message]
    assert both, [(s.level, s.message) for s in found]
    assert all(s.level == "WARN" for s in both)
