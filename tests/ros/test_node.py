# SPDX-License-Identifier: MIT
"""The twin node on a real ROS 2 graph: in this process (one executor, the twin and a probe
node), and across processes (twin_node and shaker_commander as programs)."""
from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rclpy.context import Context
from rclpy.exceptions import InvalidHandle
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float64
from std_srvs.srv import SetBool, Trigger
from visualization_msgs.msg import MarkerArray

import msg_adapters as ma
from sawtooth_twin.errors import SceneError
from sawtooth_twin.recording.verify import reproduce
from sawtooth_twin.ros import interface as qos
from sawtooth_twin.ros.commander import ShakerCommander
from sawtooth_twin.ros.node import TwinNode
from sawtooth_twin.ros.parameters import ParameterRefused
from sawtooth_twin.ros.twin import Twin
from tests.support import ROOT

pytestmark = pytest.mark.ros  # nodes on a real ROS 2 graph


class Probe(Node):
    """What another node of the lab would do: command the shaker, listen to the twin."""

    def __init__(self, ns: str, context: Context) -> None:
        super().__init__(f"probe_{ns.strip('/')}", context=context)
        self.ns = ns
        self.poses: list[PoseArray] = []
        self.clouds: list[PointCloud2] = []
        self.drift: list[float] = []
        self.diagnostics: list[DiagnosticArray] = []
        self.markers: list[MarkerArray] = []
        sub = self.create_subscription
        sub(PoseArray, f"{ns}/particles", self.poses.append, qos.STREAM)
        sub(PointCloud2, f"{ns}/particles/cloud", self.clouds.append, qos.STREAM)
        sub(Float64, f"{ns}/drift_speed", lambda m: self.drift.append(m.data), qos.STATUS)
        sub(DiagnosticArray, "/diagnostics", self.diagnostics.append, qos.STATUS)
        sub(MarkerArray, f"{ns}/channel/markers", self.markers.append, qos.LATCHED)
        self.amplitude = self.create_publisher(Float64, f"{ns}/shaker/amplitude", qos.COMMAND)
        self.frequency = self.create_publisher(Float64, f"{ns}/shaker/frequency", qos.COMMAND)
        self.reset = self.create_client(Trigger, f"{ns}/sawtooth_twin/reset")
        self.pause = self.create_client(SetBool, f"{ns}/sawtooth_twin/pause")

    def levels(self) -> list[tuple[str, str]]:
        """(level, message) of this twin's statuses (named after its node: other tests'
        twins share the domain)."""
        return [(s.level, s.message) for d in self.diagnostics
                for s in ma.diagnostic_statuses(d) if s.name == f"{self.ns}/sawtooth_twin"]


@pytest.fixture
def graph(context, tmp_path, request):
    """A twin (namespace /<test name>, as fast as it can, recording) and a probe, spun by one
    executor; ``spin_until(pred)`` spins until pred() holds."""
    ns = "/" + request.node.name.split("[")[0][-40:]
    twin = TwinNode(namespace=ns, context=context, parameter_overrides=[
        Parameter("real_time_factor", value=0.0), Parameter("record", value=str(tmp_path / "r.mcap")),
        Parameter("drift_window", value=2.0)])
    probe = Probe(ns, context)
    ex = SingleThreadedExecutor(context=context)
    ex.add_node(twin)
    ex.add_node(probe)

    def spin_until(pred, timeout=60.0):
        end = time.monotonic() + timeout
        while not pred():
            assert time.monotonic() < end, "timed out"
            ex.spin_once(timeout_sec=0.02)

    def publish(pub, value):
        spin_until(lambda: pub.get_subscription_count() > 0)
        pub.publish(Float64(data=value))

    def call(client, request):
        assert client.wait_for_service(timeout_sec=10)
        future = client.call_async(request)
        spin_until(future.done)
        return future.result()

    yield twin, probe, spin_until, publish, call
    ex.remove_node(probe)
    ex.remove_node(twin)
    probe.destroy_node()
    twin.destroy_node()
    ex.shutdown()


def test_poses_at_the_rate_markers_latched_and_recorded_as_published(graph):
    twin, probe, spin_until, _, _ = graph
    spin_until(lambda: len(probe.poses) >= 30 and len(probe.clouds) >= 30 and probe.markers)
    stamps = np.array([ma.nanoseconds(p.header.stamp) for p in probe.poses])
    # every frame ends on the whole step nearest to k / 30 s (dt = 10 us)
    steps = stamps // 10**4
    k = np.rint(steps * 30 / 1e5)
    assert np.array_equal(np.rint(k * 1e5 / 30), steps) and np.all(np.diff(k) > 0)
    assert len(probe.poses) >= 0.8 * (stamps[-1] - stamps[0]) / 33_333_333  # few lost
    assert probe.poses[0].header.frame_id == "channel"
    walls = ma.marker_polylines(probe.markers[0])["walls"]
    assert len(walls) == len(twin.twin.sim.geometry.polylines)
    cloud = ma.cloud_arrays(probe.clouds[-1])
    assert cloud["tracer"].sum() == twin.twin.sim.tracers.sum() and len(cloud["id"]) == 126

    twin.close_recording()
    with open(twin.recorder.path, "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        recorded = {ma.nanoseconds(m.header.stamp): m for _, ch, _, m in
                    reader.iter_decoded_messages(topics=[f"{twin.get_namespace()}/particles"])}
        # the topics the interface table calls framed carry the node's frame_id (a
        # MarkerArray in each marker's header), the others are not framed by it
        frames = {}
        for _, ch, _, m in reader.iter_decoded_messages():
            headers = [k.header for k in m.markers] if hasattr(m, "markers") else \
                [m.header] if hasattr(m, "header") else []
            frames.setdefault(ch.topic, set()).update(h.frame_id for h in headers)
    for t in qos.TOPICS.values():
        name = t.under(twin.get_namespace())
        if t.framed:
            assert frames[name] == {twin.frame_id}, name
        elif name in frames:
            assert twin.frame_id not in frames[name], name
    for msg in probe.poses:  # the same message went to the graph and to the file
        rec = recorded[ma.nanoseconds(msg.header.stamp)]
        got = [(p.position.x, p.position.y, p.orientation.w, p.orientation.x) for p in msg.poses]
        assert got == [(p.position.x, p.position.y, p.orientation.w, p.orientation.x)
                       for p in rec.poses]


def test_commands_drive_the_spheres_and_a_recording_replays_exactly(graph, monkeypatch):
    twin, probe, spin_until, publish, _ = graph
    publish(probe.amplitude, 0.012)
    spin_until(lambda: twin.twin.sim.drive.amplitude == 0.012)
    t0 = twin.twin.time
    spin_until(lambda: twin.twin.time > t0 + 3.0)
    strong = probe.drift[-1]
    publish(probe.amplitude, 0.004)
    spin_until(lambda: twin.twin.sim.drive.amplitude == 0.004)
    t0 = twin.twin.time
    spin_until(lambda: twin.twin.time > t0 + 3.0)
    weak = probe.drift[-1]
    assert strong < 2 * weak < 0  # a larger amplitude drives the spheres faster towards -y
    publish(probe.amplitude, 0.0)
    t0 = twin.twin.time
    spin_until(lambda: twin.twin.time > t0 + 3.0 and len(probe.clouds) > 2)
    cloud = ma.cloud_arrays(probe.clouds[-1])
    assert np.hypot(cloud["vx"], cloud["vy"]).max() < 0.05  # at rest
    twin.close_recording()
    kept = []   # verify runs the twin as the node does, so its engine logs stay bounded too
    original = Twin.run_towards

    def run_towards(self, step):
        start = self.sim.step_count
        done = original(self, step)
        ends = np.concatenate([self.sim.pair_events[:, 3], self.sim.wall_events[:, 2]])
        kept.append(bool(np.all(ends >= start)))   # the events of this call at most
        return done

    monkeypatch.setattr(Twin, "run_towards", run_towards)
    c = reproduce(twin.recorder.path)
    assert c.commands == 3 and c.frames > 250 and c.max_difference == 0.0
    assert len(kept) >= c.frames and all(kept)


@pytest.mark.parametrize("value", [math.nan, math.inf, -0.002, 1.5])
def test_bad_commands_and_parameters_are_refused_and_the_twin_runs_on(graph, value):
    twin, probe, spin_until, publish, _ = graph
    spin_until(lambda: len(probe.poses) > 2)
    before = twin.twin.sim.drive
    publish(probe.amplitude, value)
    spin_until(lambda: any(lv == "WARN" and "rejected amplitude command" in m
                           for lv, m in probe.levels()))
    assert twin.rejections == 1
    result = twin.set_parameters([Parameter("amplitude", value=value)])[0]
    assert not result.successful and "amplitude" in result.reason
    assert not twin.set_parameters([Parameter("frequency", value=float("nan"))])[0].successful
    assert not twin.set_parameters([Parameter("scene", value="other")])[0].successful  # read only
    assert twin.rejections == 4  # each refusal counted once (rclpy's range check is after)
    assert twin.set_parameters([Parameter("use_sim_time", value=False)])[0].successful  # rclpy's
    assert twin.twin.sim.drive == before
    assert twin.get_parameter("amplitude").value == before.amplitude
    n = len(probe.poses)
    spin_until(lambda: len(probe.poses) > n + 5)  # still publishing
    assert twin.set_parameters([Parameter("publish_rate", value=10.0)])[0].successful
    n = len(probe.poses)
    spin_until(lambda: len(probe.poses) > n + 3)
    last = [ma.nanoseconds(p.header.stamp) for p in probe.poses[-3:]]
    assert np.diff(last).tolist() == [10**8, 10**8]


def test_failure_reports_error_closes_the_recording_and_reset_recovers(graph):
    twin, probe, spin_until, _, call = graph
    spin_until(lambda: len(probe.poses) > 2)
    assert call(probe.pause, SetBool.Request(data=True)).success
    spin_until(lambda: True)
    t_ns = twin.twin.time_ns  # integer ns: no float equality of times
    for _ in range(20):
        spin_until(lambda: True)
    assert twin.twin.time_ns == t_ns  # paused
    twin.twin.sim.state.trans[3, 7, 1] = np.nan
    call(probe.pause, SetBool.Request(data=False))
    spin_until(lambda: any(lv == "ERROR" for lv, _ in probe.levels()))
    assert twin.recorder.closed
    with open(twin.recorder.path, "rb") as fh:  # closed cleanly, with its summary
        assert make_reader(fh).get_summary().statistics.message_count > 0
    n = len(probe.poses)
    for _ in range(20):
        spin_until(lambda: True)
    assert len(probe.poses) <= n + 5  # stopped (a few may still have been on the way)
    reply = call(probe.reset, Trigger.Request())
    assert reply.success and "NaN" in reply.message
    n = len(probe.poses)
    spin_until(lambda: len(probe.poses) > n + 3)
    assert ma.nanoseconds(probe.poses[-1].header.stamp) > t_ns


def test_a_second_clock_on_the_twins_clock_topic_is_reported(graph, context):
    """Two rigs that leave /clock shared (no remap) give sim-time nodes two clocks; the twin
    says so in a WARN diagnostic."""
    twin, probe, spin_until, _, _ = graph
    other = probe.create_publisher(ClockMsg, "/clock", qos.CLOCK)  # another rig's clock
    spin_until(lambda: any(lv == "WARN" and "2 publishers on /clock" in m
                           for lv, m in probe.levels()))
    probe.destroy_publisher(other)


# ----------------------------------------------------------------------------- other processes
def ros_program(module: str, *ros_args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", module, "--ros-args", *ros_args],
                            cwd=ROOT, env=dict(os.environ), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)


def test_twin_and_commander_programs_over_the_graph(context, tmp_path):
    """twin_node paced to the wall clock with a shaker_commander: the probe gets poses at the
    rate, the commands reach the twin and the recording, and the run ends at its duration."""
    mcap = tmp_path / "x.mcap"
    twin = ros_program("sawtooth_twin.ros.node", "--params-file", str(ROOT / "config/twin.yaml"),
                       "-r", "__ns:=/xp", "-p", "duration:=6.0", "-p", "publish_rate:=20.0",
                       "-p", f"record:={mcap}")
    commander = ros_program("sawtooth_twin.ros.commander", "-r", "__ns:=/xp", "-p",
                            "profile:=sweep", "-p", "use_sim_time:=true")
    probe = Probe("/xp", context)
    ex = SingleThreadedExecutor(context=context)
    ex.add_node(probe)
    try:
        end = time.monotonic() + 120
        while twin.poll() is None and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        out = twin.communicate(timeout=30)[0]
    finally:
        commander.send_signal(signal.SIGINT)
        commander.wait(timeout=20)
        ex.shutdown()
        probe.destroy_node()
    assert twin.returncode == 0, out
    assert "duration 6 s reached" in out
    stamps = [ma.nanoseconds(p.header.stamp) for p in probe.poses]
    # on the 20 Hz grid of simulated time; best-effort QoS may drop a frame now and then, and
    # on a loaded machine discovery can take a few seconds of the run
    gaps = np.diff(stamps)
    assert len(stamps) >= 40 and np.all(gaps > 0) and np.all(gaps % 50_000_000 == 0)
    assert np.mean(gaps == 50_000_000) > 0.8
    c = reproduce(mcap)
    assert c.frames == 120 and c.commands >= 2 and c.max_difference == 0.0
    with open(mcap, "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        sent = [m.data for _, ch, _, m in reader.iter_decoded_messages(
            topics=["/xp/shaker/amplitude"])]
    assert sent[:2] == pytest.approx([0.002, 0.003])  # the sweep's first steps


BAD_AT_START = [
    (("-p", "amplitude:=1.5"), "parameter amplitude = 1.5 is outside the allowed range [0, 1]"),
    (("-p", "publish_rate:=0"), "parameter publish_rate = 0.0 is outside the allowed range"),
    (("-p", "duration:=soon"), "parameter duration = 'soon' is not a number; allowed: [0, "),
    (("-p", "overwrite:=3"), "parameter overwrite = 3 is not a bool"),
    (("-p", "frame_id:=/world"), "parameter frame_id = '/world'"),
    (("-p", "rerun:=http://localhost:9876"), "parameter rerun = 'http://localhost:9876': allowed "
                                             "rerun:// or rerun+http://"),
    (("-p", "fixed_frame_id:=channel"), "fixed_frame_id and frame_id are both 'channel'")]


def test_a_bad_parameter_at_start_is_one_line_and_exit_2():
    """Row 2 of issue 11 at start: a value out of range (an integer, as typed, included) or of
    the wrong type ends twin_node with status 2 and one line naming it, before the scene is
    built (the pair of frames once it is read). (The programs run side by side.)"""
    programs = [ros_program("sawtooth_twin.ros.node", *args) for args, _ in BAD_AT_START]
    try:
        outs = [p.communicate(timeout=120)[0] for p in programs]
    finally:
        for p in programs:
            if p.poll() is None:  # it did not refuse: it runs, and must not outlive the test
                p.kill()
                p.communicate()
    for p, out, (_, named) in zip(programs, outs, BAD_AT_START):
        assert p.returncode == 2, out
        assert out.splitlines() == [out.strip()], out
        assert out.startswith("twin_node: ParameterRefused: ") and named in out, out



def _constructed(exc: BaseException, cls: type):
    """The instance of ``cls`` whose constructor raised ``exc`` (from the traceback's frames)."""
    tb = exc.__traceback__
    while tb is not None:
        obj = tb.tb_frame.f_locals.get("self")
        if isinstance(obj, cls):
            return obj
        tb = tb.tb_next
    raise AssertionError(f"no {cls.__name__} in the traceback")


@pytest.mark.parametrize("cls, overrides, refused", [
    (TwinNode, [("frame_id", "/world")], ParameterRefused),  # while declaring the parameters
    (TwinNode, [("fixed_frame_id", "channel")], ParameterRefused),  # once the scene is built
    (TwinNode, [("record", "{existing}")], FileExistsError),  # with publishers and services
    (ShakerCommander, [("profile", "no_such_profile")], SceneError),
])
def test_a_node_refused_at_start_is_destroyed_before_the_error_leaves_it(
        context, tmp_path, cls, overrides, refused):
    """main() never gets a node whose constructor raised, so the node tears itself down: left
    to the garbage collector, it would be destroyed after rclpy shut down, out of order (one
    suspect of a twin_node that hung at exit after its one-line refusal, seen once)."""
    existing = tmp_path / "keep.mcap"
    existing.write_bytes(b"precious")
    params = [Parameter(k, value=v.format(existing=existing)) for k, v in overrides]
    with pytest.raises(refused) as info:
        cls(namespace="/refused", context=context, parameter_overrides=params)
    node = _constructed(info.value, cls)
    with pytest.raises(InvalidHandle):  # rclpy's error for a node that was destroyed
        node.get_name()
    assert existing.read_bytes() == b"precious"

def test_existing_recording_is_not_overwritten(tmp_path):
    mcap = tmp_path / "keep.mcap"
    mcap.write_bytes(b"precious")
    p = ros_program("sawtooth_twin.ros.node", "-p", f"record:={mcap}")
    out = p.communicate(timeout=60)[0]
    assert p.returncode == 2 and "overwrite" in out
    assert mcap.read_bytes() == b"precious"
