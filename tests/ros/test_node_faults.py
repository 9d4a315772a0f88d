# SPDX-License-Identifier: MIT
"""Faults a lab meets, with twin_node as a program on a real ROS 2 graph: its recording fills a
real (tmpfs) disk, and a flood of commands. The twin runs on through both, and says so on
/diagnostics."""
from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from std_msgs.msg import Float64
from std_srvs.srv import SetBool

import msg_adapters as ma
from sawtooth_twin.cli import main
from sawtooth_twin.ros import interface as qos
from sawtooth_twin.ros.record_file import RECORDING_FAILED
from tests.support import ROOT

pytestmark = pytest.mark.ros  # nodes on a real ROS 2 graph


@pytest.fixture
def full_disk(tmp_path) -> Path:
    """A 600 KiB tmpfs mounted for the test (root only, as in CI), unmounted after."""
    if os.geteuid() != 0:
        pytest.skip("a real full disk needs a tmpfs mounted by root (CI runs as root); "
                    "the recorder's unit tests (test_recording_faults.py) cover a full disk "
                    "without one")
    mnt = tmp_path / "small"
    mnt.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=600k", "tmpfs", str(mnt)],
                          capture_output=True, text=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.strip() or done.returncode}")
    try:
        yield mnt
    finally:
        subprocess.run(["umount", "-l", str(mnt)], check=True)


def twin_node(ns: str, *params: str, log: Path) -> subprocess.Popen:
    args = [a for p in params for a in ("-p", p)]
    with open(log, "w") as out:
        return subprocess.Popen([sys.executable, "-m", "sawtooth_twin.ros.node", "--ros-args",
                                 "-r", f"__ns:={ns}", *args], cwd=ROOT, env=dict(os.environ),
                                stdout=out, stderr=subprocess.STDOUT)


class Listener:
    """Reads the statuses of one twin (by its node name) and counts its poses."""

    def __init__(self, ctx: Context, ns: str) -> None:
        self.node = rclpy.create_node(f"listener_{ns.strip('/')}", context=ctx)
        self.name, self.statuses, self.pose_times = f"{ns}/sawtooth_twin", [], []
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._diag, qos.STATUS)
        self.node.create_subscription(PoseArray, f"{ns}/particles",
                                      lambda m: self.pose_times.append(
                                          ma.nanoseconds(m.header.stamp) * 1e-9), qos.STREAM)
        self.executor = SingleThreadedExecutor(context=ctx)
        self.executor.add_node(self.node)

    def _diag(self, msg: DiagnosticArray) -> None:
        self.statuses += [s for s in ma.diagnostic_statuses(msg) if s.name == self.name]

    def spin_until(self, done, timeout: float) -> None:
        end = time.monotonic() + timeout
        while not done():
            assert time.monotonic() < end, "timed out"
            self.executor.spin_once(timeout_sec=0.02)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()


def test_a_full_disk_stops_the_recording_and_not_the_twin(full_disk, context, tmp_path):
    record, log = full_disk / "run.mcap", tmp_path / "twin.log"
    listener = Listener(context, "/full")
    # paused until this listener hears it, so that a slow discovery (a loaded machine) cannot
    # hide the failure's first seconds: at real_time_factor 0 they take a fraction of one
    proc = twin_node("/full", "real_time_factor:=0", "duration:=8", f"record:={record}",
                     "start_paused:=true", log=log)
    try:
        pause = listener.node.create_client(SetBool, "/full/sawtooth_twin/pause")
        listener.spin_until(lambda: proc.poll() is not None or (
            pause.service_is_ready() and listener.statuses), timeout=600)
        assert proc.poll() is None, log.read_text()
        played = pause.call_async(SetBool.Request(data=False))
        listener.spin_until(lambda: played.done(), timeout=60)
        assert played.result().success
        listener.spin_until(lambda: proc.poll() is not None, timeout=600)
        listener.spin_until(lambda: True, timeout=1)
    finally:
        if proc.poll() is None:
            proc.kill()
        listener.close()
    out = log.read_text()
    assert proc.returncode == RECORDING_FAILED == 3, out
    assert "Traceback" not in out and "duration 8 s reached" in out    # it ran to its end
    errors = [line for line in out.splitlines() if "[ERROR]" in line]
    assert len(errors) == 1, errors
    m = re.search(rf"recording to {re.escape(str(record))} stopped: No space left on device "
                  r"\(ENOSPC\); the file keeps the (\d+) messages of its complete chunks "
                  r"\(up to t = [0-9.]+ s\); make it whole with: sawtooth-twin recover "
                  + re.escape(str(record)), errors[0])
    assert m, errors[0]
    kept = int(m.group(1))

    stopped = [k for k, s in enumerate(listener.statuses) if "recording stopped" in s.message]
    assert stopped, [s.message for s in listener.statuses]
    after = listener.statuses[stopped[0]:]                   # ERROR from then on
    assert all(s.level == "ERROR" and s.message.startswith(
        "recording stopped: No space left on device (ENOSPC)") for s in after)
    failed_at = float(after[0].values["simulated_time_s"])
    assert 0.5 < failed_at < 7.0 and float(after[-1].values["simulated_time_s"]) > failed_at + 1
    assert after[-1].values["recording"].startswith("stopped: No space left")
    assert before_and_after(listener.pose_times, failed_at)  # the poses went on

    fixed = tmp_path / "fixed.mcap"   # the command the line names makes the file whole
    assert main(["recover", str(record), "--out", str(fixed)]) == 0
    from mcap.reader import make_reader
    with open(fixed, "rb") as f:
        assert make_reader(f).get_summary().statistics.message_count == kept


def before_and_after(times: list[float], t: float) -> bool:
    """Poses were published both before ``t`` and more than a second after it."""
    return any(x < t for x in times) and any(x > t + 1.0 for x in times)


def test_a_flood_of_commands_is_counted_and_named_as_why_the_twin_is_behind(context, tmp_path):
    """At real_time_factor 100 the twin is always behind; the WARN says commands are not why
    until a flood of them arrives faster than it can apply them. Every command sent is either
    received or counted as dropped."""
    ns, log = "/flood", tmp_path / "twin.log"
    listener = Listener(context, ns)
    pub = listener.node.create_publisher(Float64, f"{ns}/shaker/amplitude", qos.COMMAND)
    proc = twin_node(ns, "real_time_factor:=100", log=log)
    try:
        def last(key):
            return float(listener.statuses[-1].values.get(key, 0)) if listener.statuses else 0

        def warned(words):
            return any(s.level == "WARN" and words in s.message for s in listener.statuses)

        listener.spin_until(lambda: pub.get_subscription_count() > 0 and warned(
            "the simulation is slower than asked (commands are not why"), timeout=300)
        pub.publish(Float64(data=0.0075))                 # the twin now follows this publisher
        listener.spin_until(lambda: last("commands_received") >= 1, timeout=60)
        sent, end = 1, time.monotonic() + 4.0
        while time.monotonic() < end:                     # ~ a thousand commands per spin
            for _ in range(200):
                pub.publish(Float64(data=0.008 if sent % 2 else 0.0075))
                sent += 1
            listener.executor.spin_once(timeout_sec=0.001)
        listener.spin_until(lambda: last("commands_received") + last("commands_dropped")
                            >= sent, timeout=120)
        assert last("commands_received") + last("commands_dropped") == sent
        assert warned("because commands arrive faster than it can apply them")
        flood = [s for s in listener.statuses if "because commands arrive" in s.message]
        assert all("dropped on shaker/amplitude" in s.message for s in flood)
        # (the statuses while it was starting, if it took a second, have no command counts)
        running = [s.values for s in listener.statuses if "starting_for_s" not in s.values]
        assert max(float(v["commands_dropped_per_s"]) for v in running) > 100
        assert max(float(v["commands_received_per_s"]) for v in running) > 0
        assert proc.poll() is None                        # it ran through the flood
    finally:
        proc.terminate()
        proc.wait(timeout=60)
        listener.close()
    assert proc.returncode == 0 and "Traceback" not in log.read_text()
