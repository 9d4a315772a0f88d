# SPDX-License-Identifier: MIT
"""Two rigs in one ROS domain, as a lab would run them: two ``twin_node`` programs in the
namespaces /rig1 and /rig2, each with /clock remapped into its namespace, and a
``shaker_commander`` on rig1's simulated clock; this process plays the other nodes of the lab
(a probe, a sim-time node per rig, ``ros2 param``-style parameter clients, a /rosout reader).

The processes are started once for the module (``rigs``); the tests run in file order and the
last one ends the programs with SIGTERM and SIGINT and reads what they left.
"""
from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray, TwistStamped
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rcl_interfaces.msg import Log
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64
from std_srvs.srv import SetBool
from tf2_msgs.msg import TFMessage

import msg_adapters as ma
from sawtooth_twin.ros import interface as qos
from tests.support import ROOT

pytestmark = pytest.mark.ros  # nodes on a real ROS 2 graph

RIGS = ("rig1", "rig2")
TIMEOUT = 120.0  # [s wall] generous: the machine is shared


@dataclass
class Seen:
    """What the probe saw of one rig (lists appended by the executor thread)."""
    frames: list[str] = field(default_factory=list)        # frame_id of each PoseArray
    clock: list[int] = field(default_factory=list)         # stamps on <rig>/clock [ns]
    statuses: list[ma.Status] = field(default_factory=list)
    stamps: list[int] = field(default_factory=list)        # stamp of each status's array


class Lab(Node):
    """The other nodes of the lab, in one node: listens to both rigs, /clock, /diagnostics
    and /rosout, commands rig2's shaker, pauses it, and gets/sets parameters."""

    def __init__(self, context: Context) -> None:
        super().__init__("lab_probe", context=context)
        self.seen = {rig: Seen() for rig in RIGS}
        self.root_clock: list[int] = []
        self.foreign: list[ma.Status] = []    # statuses of neither rig (other tests' twins)
        self.rosout: list[tuple[str, int, str]] = []
        for rig in RIGS:
            s = self.seen[rig]
            self.create_subscription(PoseArray, f"/{rig}/particles",
                                     lambda m, s=s: s.frames.append(m.header.frame_id),
                                     qos.STREAM)
            self.create_subscription(Clock, f"/{rig}/clock",
                                     lambda m, s=s: s.clock.append(ma.nanoseconds(m.clock)),
                                     qos.CLOCK)
        self.create_subscription(Clock, "/clock",
                                 lambda m: self.root_clock.append(ma.nanoseconds(m.clock)),
                                 qos.CLOCK)
        self.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics,
                                 qos.STATUS)
        # transient local, as rcl's /rosout publishers are (history kept for 10 s): a line
        # logged before this reader was matched (a loaded host) still arrives
        self.create_subscription(Log, "/rosout",
                                 lambda m: self.rosout.append((m.name, m.level, m.msg)),
                                 QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                                            durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.amplitude2 = self.create_publisher(Float64, "/rig2/shaker/amplitude", qos.COMMAND)
        self.pause2 = self.create_client(SetBool, "/rig2/sawtooth_twin/pause")
        self.params = {rig: AsyncParameterClient(self, f"/{rig}/sawtooth_twin") for rig in RIGS}

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        for st in ma.diagnostic_statuses(msg):
            rig = st.hardware_id.strip("/")
            if rig in self.seen and st.name == f"/{rig}/sawtooth_twin":
                self.seen[rig].statuses.append(st)
                self.seen[rig].stamps.append(ma.nanoseconds(msg.header.stamp))
            else:
                self.foreign.append(st)

    def logs(self, logger: str, level: int | None = None) -> list[str]:
        return [m for name, lv, m in list(self.rosout)
                if name == logger and (level is None or lv == level)]


def sim_time_node(rig: str, context: Context) -> Node:
    """A node of the rig on simulated time, started with the README's rig arguments."""
    return Node(f"follower_{rig}", context=context,
                cli_args=["--ros-args", "-r", f"__ns:=/{rig}", "-r", "/clock:=clock"],
                parameter_overrides=[Parameter("use_sim_time", value=True)])


def wait_for(pred, what: str, timeout: float = TIMEOUT) -> None:
    end = time.monotonic() + timeout
    while not pred():
        assert time.monotonic() < end, f"timed out waiting for {what}"
        time.sleep(0.05)


def result(future, timeout: float = 30.0):
    wait_for(future.done, "a service reply", timeout)
    return future.result()


@dataclass
class Rigs:
    lab: Lab
    followers: dict[str, Node]
    programs: dict[str, subprocess.Popen]
    logs: dict[str, Path]
    recordings: dict[str, Path]

    def values(self, rig: str, *names: str) -> dict[str, object]:
        reply = result(self.lab.params[rig].get_parameters(list(names)))
        return {n: rclpy.parameter.parameter_value_to_python(v) for n, v in
                zip(names, reply.values)}

    def types(self, rig: str, *names: str) -> dict[str, int]:
        reply = result(self.lab.params[rig].get_parameters(list(names)))
        return {n: v.type for n, v in zip(names, reply.values)}

    def set(self, rig: str, name: str, value) -> tuple[bool, str]:
        reply = result(self.lab.params[rig].set_parameters([Parameter(name, value=value)]))
        (r,) = reply.results
        return r.successful, r.reason


def program(module: str, log: Path, *ros_args: str, background: bool = False
            ) -> subprocess.Popen:
    """A package program, output to ``log``. ``background``: started as a non-interactive
    shell starts a background job (``cmd &``), with SIGINT ignored."""
    pre = (lambda: signal.signal(signal.SIGINT, signal.SIG_IGN)) if background else None
    return subprocess.Popen([sys.executable, "-m", module, "--ros-args", *ros_args],
                            cwd=ROOT, env=dict(os.environ), stdout=log.open("w"),
                            stderr=subprocess.STDOUT, text=True, preexec_fn=pre)


@pytest.fixture(scope="module")
def rigs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("rigs")
    ctx = Context()
    rclpy.init(context=ctx)
    lab = Lab(ctx)
    followers = {rig: sim_time_node(rig, ctx) for rig in RIGS}
    ex = SingleThreadedExecutor(context=ctx)
    for node in (lab, *followers.values()):
        ex.add_node(node)
    spinner = threading.Thread(target=ex.spin, daemon=True)
    spinner.start()
    logs = {name: tmp / f"{name}.log" for name in (*RIGS, "commander")}
    profile = tmp / "step.yaml"  # the standard drive, then 10 mm from 1.5 s of rig1's clock
    profile.write_text("type: step\nsteps:\n  - {time: 0.0, amplitude: 0.0075, frequency: 5.0}"
                       "\n  - {time: 1.5, amplitude: 0.01}\n")
    recordings = {rig: tmp / f"{rig}.mcap" for rig in RIGS}
    # Integers for float parameters, as everyone types them; duration bounds a leaked run.
    common = ["-r", "/clock:=clock", "-p", "real_time_factor:=1", "-p", "duration:=600"]
    programs = {
        "rig1": program("sawtooth_twin.ros.node", logs["rig1"], "-r", "__ns:=/rig1", *common,
                        "-p", "frame_id:=rig1/channel", "-p", "publish_rate:=30",
                        "-p", f"record:={recordings['rig1']}"),
        "rig2": program("sawtooth_twin.ros.node", logs["rig2"], "-r", "__ns:=/rig2", *common,
                        "-p", "frame_id:=rig2/channel", "-p", "fixed_frame_id:=lab",
                        "-p", "publish_rate:=20",
                        "-p", "drift_window:=2", "-p", f"record:={recordings['rig2']}",
                        background=True),
        "commander": program("sawtooth_twin.ros.commander", logs["commander"], "-r",
                             "__ns:=/rig1", "-r", "/clock:=clock", "-p", f"profile:={profile}",
                             "-p", "use_sim_time:=true"),
    }
    try:
        yield Rigs(lab, followers, programs, logs, recordings)
    finally:
        for p in programs.values():
            if p.poll() is None:
                p.kill()
                p.wait(timeout=30)
        ex.shutdown()
        spinner.join(timeout=10)
        for node in (lab, *followers.values()):
            node.destroy_node()
        rclpy.try_shutdown(context=ctx)


def running(rigs: Rigs) -> None:
    """Wait until both rigs publish poses and diagnostics and their followers have a time."""
    def ready():
        for rig in RIGS:
            assert rigs.programs[rig].poll() is None, rigs.logs[rig].read_text()
        return all(len(rigs.lab.seen[r].frames) > 10 and rigs.lab.seen[r].statuses
                   and rigs.followers[r].get_clock().now().nanoseconds > 0 for r in RIGS)
    wait_for(ready, "both rigs to run")


def test_each_rig_has_its_own_clock_frame_and_diagnostics(rigs):
    """Row 5 of issue 11: nothing on /clock; each rig's sim-time node follows that rig's
    clock, which never goes back; poses in the rig's frame; diagnostics named after the rig's
    node, hardware id = its namespace."""
    running(rigs)
    lab = rigs.lab
    assert lab.count_publishers("/clock") == 0 and not lab.root_clock
    for rig in RIGS:
        assert lab.count_publishers(f"/{rig}/clock") == 1
        seen = lab.seen[rig]
        clock = list(seen.clock)
        assert len(clock) > 10 and all(b > a for a, b in zip(clock, clock[1:]))
        assert set(seen.frames) == {f"{rig}/channel"}
        assert {(s.name, s.hardware_id) for s in seen.statuses} == \
            {(f"/{rig}/sawtooth_twin", f"/{rig}")}
        assert f"/{rig}/clock" in {s.topic_name for s in rigs.followers[rig].subscriptions}
    # The rigs publish at different rates, so their clocks tick on different grids: rig2 on
    # whole 1/20 s, rig1 on the 10 us steps nearest to k/30 s; each follower stays on its own.
    for _ in range(20):
        t1, t2 = (rigs.followers[r].get_clock().now().nanoseconds for r in RIGS)
        steps = t1 // 10**4
        assert t1 % 10**4 == 0 and round(round(steps * 30 / 1e5) * 1e5 / 30) == steps
        assert t2 % 50_000_000 == 0
        time.sleep(0.05)
    assert any(t % 50_000_000 for t in lab.seen["rig1"].clock)
    assert all(t % 50_000_000 == 0 for t in lab.seen["rig2"].clock)


def commander_time(lab, what: str) -> float:
    """The time [s of rig1's clock] of the rig1 commander's first log line containing
    ``what`` (its lines start "t = X s: ")."""
    line = next(m for m in lab.logs("rig1.shaker_commander") if what in m)
    return float(line.split("t = ")[1].split(" s")[0])


def commander_joined(lab) -> float:
    """Where the rig1 commander first read rig1's clock [s]."""
    return commander_time(lab, "following the clock from here")


def test_drive_parameters_show_the_drive_in_force(rigs):
    """Row 4: after a command on the topic (rig2 from this probe, rig1 from its commander on
    rig1's clock) GetParameters gives the drive in force; a refused command changes neither."""
    running(rigs)
    lab = rigs.lab
    assert rigs.values("rig2", "amplitude", "frequency") == {"amplitude": 0.0075,
                                                             "frequency": 5.0}
    wait_for(lambda: lab.amplitude2.get_subscription_count() > 0, "rig2's shaker topic")
    lab.amplitude2.publish(Float64(data=0.004))
    wait_for(lambda: rigs.values("rig2", "amplitude")["amplitude"] == 0.004,
             "rig2's amplitude parameter to follow the command")
    lab.amplitude2.publish(Float64(data=math.nan))
    wait_for(lambda: any("rejected amplitude command" in s.message
                         for s in lab.seen["rig2"].statuses), "the refusal")
    assert rigs.values("rig2", "amplitude", "frequency") == {"amplitude": 0.004,
                                                             "frequency": 5.0}
    # rig1: the profile's 10 mm at 1.5 s of rig1's simulated time
    wait_for(lambda: rigs.values("rig1", "amplitude")["amplitude"] == 0.01,
             "rig1's amplitude parameter to follow the commander")
    def sent():
        return [m for m in lab.logs("rig1.shaker_commander") if "amplitude 0.01" in m]
    wait_for(sent, "the commander's log line")
    assert len(sent()) == 1
    t_sent = commander_time(lab, "amplitude 0.01")
    t_joined = commander_joined(lab)
    # On rig1's clock, which it follows as soon as it ticks: at 1.5 s, or at once where it
    # joined the clock when that was later (matched late on a loaded host)
    assert 1.5 <= t_sent and (t_sent < 2.0 or t_sent == t_joined), (t_sent, t_joined)
    assert round(t_sent * 30, 2).is_integer()   # on rig1's 30 Hz frame grid


BAD_UPDATES = [("amplitude", 1.5), ("amplitude", math.nan), ("amplitude", math.inf),
               ("publish_rate", 0.0), ("real_time_factor", -1.0), ("drift_window", 0.0),
               ("duration", -1.0), ("frequency", "fast"), ("scene", "other")]


FIXED = {"rig1": "world", "rig2": "lab"}   # fixed_frame_id: rig1's default, rig2's own


def test_a_late_viewer_gets_each_rigs_frames_and_a_stamped_drift(rigs):
    """Issue 14, what Foxglove or RViz needs: a viewer that joins late gets, on /tf_static,
    one identity transform per rig from its fixed frame to its channel frame (transient
    local), and each rig's drift speed stamped on that rig's clock in its channel frame,
    equal to the plain Float64 of the same frame."""
    running(rigs)
    ctx = Context()   # a viewer is another program: its own DDS participant
    rclpy.init(context=ctx)
    viewer = Node("late_viewer", context=ctx)
    tf: list[TFMessage] = []
    stamped = {rig: [] for rig in RIGS}
    plain = {rig: [] for rig in RIGS}
    # tf2's static listener QoS: transient local, and a history deep enough for every
    # publisher's transform (with depth 1 the second rig's, arriving with the first, would
    # replace it in the reader's history before it is taken)
    static_listener = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                                 durability=DurabilityPolicy.TRANSIENT_LOCAL)
    viewer.create_subscription(TFMessage, "/tf_static", tf.append, static_listener)
    for rig in RIGS:
        viewer.create_subscription(TwistStamped, f"/{rig}/drift_speed/stamped",
                                   stamped[rig].append, qos.STATUS)
        viewer.create_subscription(Float64, f"/{rig}/drift_speed",
                                   lambda m, rig=rig: plain[rig].append(m.data), qos.STATUS)
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(viewer)

    def paired(rig: str) -> bool:
        # a stamped drift seen as a plain Float64 too: the two readers match the rig's
        # writers apart, so under load the plain one may start some frames later
        return bool({ma.drift_of(m)[1] for m in stamped[rig]} & set(plain[rig]))

    try:
        end = time.monotonic() + TIMEOUT
        while (len(tf) < 2 or min(len(v) for v in stamped.values()) < 5
               or not all(paired(rig) for rig in RIGS)):
            assert time.monotonic() < end, ([ma.transforms_of(m) for m in tf],
                                            {r: len(v) for r, v in stamped.items()},
                                            {r: len(v) for r, v in plain.items()})
            ex.spin_once(timeout_sec=0.1)
    finally:
        ex.shutdown()
        viewer.destroy_node()
        rclpy.try_shutdown(context=ctx)
    got = sorted((t for m in tf for t in ma.transforms_of(m)), key=lambda t: t[1])  # by child
    assert [(parent, child, pose) for parent, child, _, pose in got] == [
        (FIXED[rig], f"{rig}/channel", (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)) for rig in RIGS]
    for rig in RIGS:
        assert {m.header.frame_id for m in stamped[rig]} == {f"{rig}/channel"}
        drift = [ma.drift_of(m) for m in stamped[rig]]
        assert all(b[0] > a[0] for a, b in zip(drift, drift[1:]))
        assert {v for _, v in drift} & set(plain[rig])   # the same values as the Float64
    assert all(t % 50_000_000 == 0 for t, _ in (ma.drift_of(m) for m in stamped["rig2"]))


def test_parameters_take_integers_and_every_refusal_is_logged_counted_and_warned(rigs):
    """Rows 2 and 3 at run time, through the parameter services as ``ros2 param set`` uses
    them: integers for float parameters, and every refused update (out of range, NaN, inf,
    wrong type, read only) logged, counted in rejected_inputs and reported as a WARN."""
    running(rigs)
    lab = rigs.lab
    # started with integers (-p duration:=600, publish_rate:=20, ...): held as doubles
    assert rigs.values("rig2", "duration", "publish_rate", "drift_window",
                       "real_time_factor") == {"duration": 600.0, "publish_rate": 20.0,
                                               "drift_window": 2.0, "real_time_factor": 1.0}
    assert set(rigs.types("rig2", "duration", "publish_rate").values()) == \
        {Parameter.Type.DOUBLE.value}
    assert rigs.set("rig2", "drift_window", 3) == (True, "")
    assert rigs.values("rig2", "drift_window") == {"drift_window": 3.0}
    assert rigs.types("rig2", "drift_window") == {"drift_window": Parameter.Type.DOUBLE.value}

    seen = lab.seen["rig2"]
    wait_for(lambda: seen.statuses, "rig2's diagnostics")
    before = int(seen.statuses[-1].values["rejected_inputs"])
    n_warnings = len(lab.logs("rig2.sawtooth_twin", Log.WARN))
    unchanged = rigs.values("rig2", *{n for n, _ in BAD_UPDATES})
    for name, value in BAD_UPDATES:
        ok, reason = rigs.set("rig2", name, value)
        assert not ok and reason, (name, value)
    assert rigs.values("rig2", *unchanged) == unchanged
    wait_for(lambda: int(seen.statuses[-1].values["rejected_inputs"]) >= before
             + len(BAD_UPDATES), "rejected_inputs to count the refusals", 30)
    assert int(seen.statuses[-1].values["rejected_inputs"]) == before + len(BAD_UPDATES)
    warns = [s.message for s in seen.statuses if s.level == "WARN"
             and s.message.startswith("rejected parameter update")]
    for name, _ in BAD_UPDATES:
        assert any(f"parameter {name} " in m for m in warns), name
    wait_for(lambda: len(lab.logs("rig2.sawtooth_twin", Log.WARN))
             >= n_warnings + len(BAD_UPDATES), "the warnings on /rosout", 30)
    assert rigs.programs["rig2"].poll() is None  # and the node runs on


def test_a_paused_rig_keeps_a_heartbeat_and_no_value_is_nan(rigs):
    """Row 6: while rig2 is paused its simulated time stands, yet /diagnostics goes on (OK,
    "paused"); rig1 and its follower run on. No diagnostic value of either rig is NaN or inf,
    the first ones (before the real-time factor is measured) included."""
    running(rigs)
    lab = rigs.lab
    assert rigs.lab.pause2.wait_for_service(timeout_sec=30)
    assert result(lab.pause2.call_async(SetBool.Request(data=True))).success
    seen = lab.seen["rig2"]
    start = len(seen.statuses)

    def heartbeats():
        return [(st, t) for st, t in zip(seen.statuses[start:], seen.stamps[start:])
                if st.level == "OK" and st.message == "paused"]
    wait_for(lambda: len(heartbeats()) >= 4, "heartbeats while paused")
    # simulated time stood still (the last tick of rig2's clock): they came on wall time
    assert {t for _, t in heartbeats()} == {max(lab.seen["rig2"].clock)}
    frozen = rigs.followers["rig2"].get_clock().now().nanoseconds
    t1 = rigs.followers["rig1"].get_clock().now().nanoseconds
    wait_for(lambda: rigs.followers["rig1"].get_clock().now().nanoseconds > t1 + 10**9,
             "rig1's follower to go on")
    assert rigs.followers["rig2"].get_clock().now().nanoseconds == frozen
    for rig in RIGS:
        statuses = lab.seen[rig].statuses
        assert any("real_time_factor" in s.values for s in statuses)
        # paced rigs report how late their frames are against the wall-clock schedule
        paced = [s.values for s in statuses if "frame_lateness_max_periods" in s.values]
        assert paced and all(int(v["late_frames"]) >= 0 for v in paced)
        assert_no_nan(statuses, rig)


def assert_no_nan(statuses: list[ma.Status], where: str) -> None:
    """Every value of every status is a finite number or a word."""
    for st in statuses:
        for key, text in st.values.items():
            try:
                number = float(text)
            except ValueError:
                continue  # a word, e.g. stability "ok" or last_rejection
            assert math.isfinite(number), (where, st.message, key, text)


def test_sigterm_and_sigint_end_the_rigs_cleanly(rigs):
    """Row 1: SIGTERM (rig1, and the commander) and SIGINT to a background job (rig2, started
    with SIGINT ignored): exit 0, no traceback, the recording closed with its summary, and
    every log line delivered to /rosout, the last one included."""
    running(rigs)
    lab = rigs.lab
    # past the commander's step at 1.5 s of rig1's clock, which its recording must hold (run
    # alone, or after quick tests, the rigs are younger than that)
    wait_for(lambda: rigs.followers["rig1"].get_clock().now().nanoseconds > 2.5e9,
             "rig1's clock past 2.5 s")
    for name, sig in (("rig1", signal.SIGTERM), ("rig2", signal.SIGINT),
                      ("commander", signal.SIGTERM)):
        rigs.programs[name].send_signal(sig)
    for name, p in rigs.programs.items():
        assert p.wait(timeout=60) == 0, rigs.logs[name].read_text()
        out = rigs.logs[name].read_text()
        assert "Traceback" not in out and "Failed to publish" not in out, out
        assert "stopping" in out
    for rig, sig in (("rig1", "SIGTERM"), ("rig2", "SIGINT")):
        out = rigs.logs[rig].read_text()
        assert f"{sig}: stopping" in out and "recording closed" in out
        closing = [m for m in out.splitlines() if "recording closed" in m][0]
        count = int(closing.split("(")[-1].split(" messages")[0])
        with open(rigs.recordings[rig], "rb") as fh:
            reader = make_reader(fh, decoder_factories=[DecoderFactory()])
            assert reader.get_summary().statistics.message_count == count
            frames = {m.header.frame_id for _, _, _, m in reader.iter_decoded_messages(
                topics=[f"/{rig}/particles/cloud"])}
            recorded = [st for _, _, _, m in reader.iter_decoded_messages(
                topics=["/diagnostics"]) for st in ma.diagnostic_statuses(m)]
            tf = [t for _, _, _, m in reader.iter_decoded_messages(topics=["/tf_static"])
                  for t in ma.transforms_of(m)]
            drift = {m.log_time: (d.data,) for _, _, m, d in reader.iter_decoded_messages(
                topics=[f"/{rig}/drift_speed"])}
            stamped = {m.log_time: ma.drift_of(d) for _, _, m, d in
                       reader.iter_decoded_messages(topics=[f"/{rig}/drift_speed/stamped"])}
        assert frames == {f"{rig}/channel"}
        assert [(p, c) for p, c, _, _ in tf] == [(FIXED[rig], f"{rig}/channel")]
        # every drift value recorded twice, plain and stamped with its own log time
        assert len(drift) > 10 and {t: (v,) for t, (_, v) in stamped.items()} == drift
        assert all(t == stamp for t, (stamp, _) in stamped.items())
        # the first diagnostic comes before a second of running: its real-time factor is
        # not known yet and is left out rather than sent as NaN
        assert "real_time_factor" not in recorded[0].values
        assert_no_nan(recorded, rig)
        wait_for(lambda: any("recording closed" in m
                             for m in lab.logs(f"{rig}.sawtooth_twin")), "the last log line",
                 30)
    # rig1's recording holds the commander's 10 mm at 1.5 s of rig1's clock
    with open(rigs.recordings["rig1"], "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        commands = [(m.log_time, d.data) for _, _, m, d in reader.iter_decoded_messages(
            topics=["/rig1/shaker/amplitude"])]
    assert [v for _, v in commands][:2] == [0.0075, 0.01]
    # Received at 1.5 s of rig1's clock or soon after; or, when the commander joined rig1's
    # clock after that (a loaded host), after it sent the step at once where it joined (its
    # own log says which; the recording alone cannot tell)
    t_sent = commander_time(lab, "amplitude 0.01")
    assert 1.5e9 <= commands[1][0] and commands[1][0] >= t_sent * 1e9
    assert commands[1][0] < 2.0e9 or t_sent == commander_joined(lab), (commands, t_sent)
