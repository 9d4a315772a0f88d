# SPDX-License-Identifier: MIT
"""The ROS 2 simulation standard on the twin, on a real graph: an independent rclpy client (the
Controller, what a test orchestrator or an RL loop would be) calls simulation_interfaces'
services and the SimulateSteps action; lockstep stepping is bit-exact against a free run, its
recording verifies with 0 m; start_paused; the publishers' QoS overrides."""
from __future__ import annotations

import os
import re
import shlex
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from action_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray
from rclpy.action import ActionClient
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2
from simulation_interfaces.action import SimulateSteps
from simulation_interfaces.msg import Result, SimulationState, SimulatorFeatures
from simulation_interfaces.srv import (
    GetSimulationState,
    GetSimulatorFeatures,
    ResetSimulation,
    SetSimulationState,
    StepSimulation,
)
from std_msgs.msg import Float64
from std_srvs.srv import SetBool, Trigger
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

import msg_adapters as ma
from sawtooth_twin import Scene
from sawtooth_twin.recording.reader import Recording
from sawtooth_twin.recording.verify import reproduce
from sawtooth_twin.resources import find_scene
from sawtooth_twin.ros import interface as qos
from sawtooth_twin.ros.node import TwinNode
from sawtooth_twin.ros.parameters import ParameterRefused
from sawtooth_twin.ros.twin import Twin, with_drive
from tests.support import ROOT

pytestmark = pytest.mark.ros  # nodes on a real ROS 2 graph

F = SimulatorFeatures
S = SimulationState
DT_NS = 10_000  # the standard scene's dt = 10 us
# Every feature the twin claims, and the test below that exercises it
EXERCISED = {
    F.SIMULATION_RESET: "test_reset_simulation_resets_the_state_only_and_refuses_other_scopes",
    F.SIMULATION_RESET_STATE: "test_reset_simulation_resets_the_state_only_and_refuses_other_scopes",
    F.SIMULATION_STATE_GETTING: "test_play_pause_stop_and_the_standards_codes_for_refusals",
    F.SIMULATION_STATE_SETTING: "test_play_pause_stop_and_the_standards_codes_for_refusals",
    F.SIMULATION_STATE_PAUSE: "test_play_pause_stop_and_the_standards_codes_for_refusals",
    F.STEP_SIMULATION_SINGLE: "test_step_simulation_one_and_several_steps_only_while_paused",
    F.STEP_SIMULATION_MULTIPLE: "test_lockstep_is_bit_exact_against_a_free_run_and_verifies",
    F.STEP_SIMULATION_ACTION: "test_simulate_steps_feedback_as_it_goes_and_cancel_between_slices",
}
RELIABLE = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)


class Controller(Node):
    """An independent client: the standard's services and action, ~/pause and ~/reset, and
    what the twin publishes (poses reliably: the tests override the twin's QoS so)."""

    def __init__(self, ns: str, context: Context) -> None:
        super().__init__("controller", namespace=ns, context=context)
        self.clocks: list[int] = []
        self.poses: list[PoseArray] = []
        self.markers: list[MarkerArray] = []
        self.tf_static: list[TFMessage] = []
        self.statuses: list[tuple[str, str]] = []  # (level, message) of this rig's twin
        self.create_subscription(DiagnosticArray, "/diagnostics", lambda m: self.statuses.extend(
            (s.level, s.message) for s in ma.diagnostic_statuses(m)
            if s.name == f"{ns}/sawtooth_twin"), qos.STATUS)
        self.create_subscription(Clock, "clock", lambda m: self.clocks.append(
            ma.nanoseconds(m.clock)), qos.CLOCK)
        self.create_subscription(PoseArray, "particles", self.poses.append, RELIABLE)
        self.create_subscription(MarkerArray, "channel/markers", self.markers.append, qos.LATCHED)
        self.create_subscription(TFMessage, "/tf_static", self.tf_static.append, qos.LATCHED)
        self.features = self.create_client(GetSimulatorFeatures, "get_simulator_features")
        self.get_state = self.create_client(GetSimulationState, "get_simulation_state")
        self.set_state = self.create_client(SetSimulationState, "set_simulation_state")
        self.reset = self.create_client(ResetSimulation, "reset_simulation")
        self.step = self.create_client(StepSimulation, "step_simulation")
        self.simulate = ActionClient(self, SimulateSteps, "simulate_steps")
        self.pause = self.create_client(SetBool, "sawtooth_twin/pause")
        self.trigger_reset = self.create_client(Trigger, "sawtooth_twin/reset")


@pytest.fixture
def rig(context, tmp_path, request):
    """``make(**parameters)``: a twin (namespace /<test name>, /clock remapped into it, poses
    reliable, recording, as fast as it can; ``{ns}`` in a parameter's name is the namespace)
    and a Controller on one executor; returns (twin, controller, spin_until, call, state)."""
    ns = "/" + request.node.name.split("[")[0][-40:]
    made = []
    ex = SingleThreadedExecutor(context=context)

    def spin_until(pred, timeout=120.0):
        end = time.monotonic() + timeout
        while not pred():
            assert time.monotonic() < end, "timed out"
            ex.spin_once(timeout_sec=0.02)

    def call(client, request):
        assert client.wait_for_service(timeout_sec=30)
        future = client.call_async(request)
        spin_until(future.done)
        return future.result()

    def state(target: int) -> Result:
        return call(made[1].set_state, SetSimulationState.Request(state=S(state=target))).result

    def make(**parameters):
        params = {"real_time_factor": 0.0, "record": str(tmp_path / "r.mcap"),
                  "qos_overrides.{ns}/particles.publisher.reliability": "reliable",
                  **parameters}
        controller = Controller(ns, context)  # first: it hears what the twin says at start
        twin = TwinNode(namespace=ns, context=context, cli_args=["--ros-args", "-r",
                                                                 "/clock:=clock"],
                        parameter_overrides=[Parameter(k.format(ns=ns), value=v)
                                             for k, v in params.items()])
        made.extend([twin, controller])
        ex.add_node(twin)
        ex.add_node(controller)
        return twin, controller, spin_until, call, state

    yield make
    for node in made:
        ex.remove_node(node)
        node.destroy_node()
    ex.shutdown()


def current_state(call, controller) -> int:
    reply = call(controller.get_state, GetSimulationState.Request())
    assert reply.result.result == Result.RESULT_OK
    return reply.state.state


def test_features_are_exactly_those_exercised_here_with_the_step_size(rig):
    twin, controller, _, call, _ = rig()
    reply = call(controller.features, GetSimulatorFeatures.Request()).features
    assert sorted(reply.features) == sorted(EXERCISED)
    assert all(callable(globals()[name]) for name in EXERCISED.values())
    assert list(reply.spawn_formats) == []
    assert f"step_ns: {DT_NS} " in reply.custom_info and twin.twin.dt_ns == DT_NS
    assert "the time is not reset: the clock goes on and stamps never go back" in \
        reply.custom_info


def test_start_paused_publishes_markers_tf_static_and_one_clock_then_waits(rig):
    twin, controller, spin_until, call, state = rig(start_paused=True)
    spin_until(lambda: controller.markers and controller.tf_static and controller.clocks)
    assert current_state(call, controller) == S.STATE_PAUSED
    deadline = time.monotonic() + 1.0
    spin_until(lambda: time.monotonic() > deadline)  # a second of wall time: nothing runs
    assert controller.clocks == [0] and controller.poses == [] and twin.twin.sim.step_count == 0
    twin.close_recording()  # what the twin published: one /clock, at 0
    with Recording(twin.recorder.path) as rec:
        clock = f"{twin.get_namespace()}/clock"
        assert [m.log_time for _, ch, m, _ in rec.messages([clock])] == [0]
    assert state(S.STATE_PLAYING).result == Result.RESULT_OK
    spin_until(lambda: len(controller.poses) >= 3)
    assert current_state(call, controller) == S.STATE_PLAYING


def test_without_start_paused_the_twin_plays(rig):
    twin, controller, spin_until, call, _ = rig()
    assert current_state(call, controller) == S.STATE_PLAYING
    spin_until(lambda: len(controller.poses) >= 3)
    assert twin.get_parameter("start_paused").value is False


def test_play_pause_stop_and_the_standards_codes_for_refusals(rig):
    twin, controller, spin_until, call, state = rig()
    R = SetSimulationState.Response
    spin_until(lambda: len(controller.poses) >= 3)
    assert state(S.STATE_PLAYING).result == R.ALREADY_IN_TARGET_STATE
    assert state(S.STATE_PAUSED).result == Result.RESULT_OK
    assert current_state(call, controller) == S.STATE_PAUSED
    steps = twin.twin.sim.step_count
    deadline = time.monotonic() + 0.5
    spin_until(lambda: time.monotonic() > deadline)
    assert twin.twin.sim.step_count == steps  # paused
    paused = state(S.STATE_PAUSED)
    assert paused.result == R.ALREADY_IN_TARGET_STATE and "paused already" in paused.error_message
    before = twin.twin.time_ns
    assert state(S.STATE_STOPPED).result == Result.RESULT_OK  # stopped: paused and reset
    assert current_state(call, controller) == S.STATE_STOPPED
    assert twin.twin.sim.step_count == 0 and twin.twin.time_ns == before and twin.twin.resets == 1
    spin_until(lambda: ("OK", "stopped") in controller.statuses)
    refused = state(S.STATE_PAUSED)
    assert refused.result == R.INCORRECT_TRANSITION and "cannot be paused" in refused.error_message
    assert current_state(call, controller) == S.STATE_STOPPED
    for other in (S.STATE_NO_WORLD, S.STATE_LOADING_WORLD, 9):
        assert state(other).result == Result.RESULT_FEATURE_UNSUPPORTED
    n = len(controller.poses)
    assert state(S.STATE_PLAYING).result == Result.RESULT_OK  # from the initial state
    spin_until(lambda: len(controller.poses) > n + 2)
    stamps = [ma.nanoseconds(p.header.stamp) for p in controller.poses]
    assert np.all(np.diff(stamps) > 0) and stamps[n] > before  # stamps never go back

    # an unstable twin (the engine failed) can be paused, not played until it is reset
    assert state(S.STATE_PAUSED).result == Result.RESULT_OK
    twin.twin.sim.state.trans[2, 5, 0] = np.nan
    failed = call(controller.step, StepSimulation.Request(steps=100)).result
    assert failed.result == Result.RESULT_OPERATION_FAILED and "unstable" in failed.error_message
    assert "unstable" in call(controller.get_state, GetSimulationState.Request()).result \
        .error_message
    refused = state(S.STATE_PLAYING)
    assert refused.result == R.STATE_TRANSITION_ERROR and "reset it first" in \
        refused.error_message
    reset = call(controller.reset, ResetSimulation.Request(scope=ResetSimulation.Request
                                                           .SCOPE_STATE)).result
    assert reset.result == Result.RESULT_OK and twin.twin.unstable is None
    assert state(S.STATE_PLAYING).result == Result.RESULT_OK


def test_reset_simulation_resets_the_state_only_and_refuses_other_scopes(rig):
    twin, controller, spin_until, call, state = rig(start_paused=True)
    Q = ResetSimulation.Request
    assert call(controller.step, StepSimulation.Request(steps=5000)).result.result == \
        Result.RESULT_OK
    for scope in (Q.SCOPE_DEFAULT, Q.SCOPE_TIME, Q.SCOPE_SPAWNED, Q.SCOPE_ALL,
                  Q.SCOPE_STATE | Q.SCOPE_SPAWNED):
        refused = call(controller.reset, Q(scope=scope)).result
        assert refused.result == Result.RESULT_FEATURE_UNSUPPORTED, scope
        assert "stamps never go back" in refused.error_message
    assert twin.twin.resets == 0 and twin.twin.sim.step_count == 5000
    initial = Twin(with_drive(Scene.from_yaml(find_scene("standard")), 0.0075, 5.0),
                   publish_rate=30.0, drift_window=5.0).sim.positions
    done = call(controller.reset, Q(scope=Q.SCOPE_STATE)).result
    assert done.result == Result.RESULT_OK and twin.twin.resets == 1
    assert np.array_equal(twin.twin.sim.positions, initial)
    assert twin.twin.time_ns == 5000 * DT_NS  # the clock goes on
    assert current_state(call, controller) == S.STATE_PAUSED  # a paused twin stays paused
    assert call(controller.step, StepSimulation.Request(steps=1)).result.result == \
        Result.RESULT_OK
    spin_until(lambda: controller.clocks[-1] == 5001 * DT_NS)


def test_step_simulation_one_and_several_steps_only_while_paused(rig):
    twin, controller, spin_until, call, state = rig(start_paused=True)
    spin_until(lambda: controller.clocks == [0])
    for steps, total in ((1, 1), (7, 8), (0, 8), (1, 9)):
        reply = call(controller.step, StepSimulation.Request(steps=steps)).result
        assert reply.result == Result.RESULT_OK
        assert twin.twin.sim.step_count == total and twin.twin.time_ns == total * DT_NS
        spin_until(lambda: controller.clocks[-1] == total * DT_NS)
    assert controller.clocks == [0, DT_NS, 8 * DT_NS, 9 * DT_NS]  # none for 0 steps
    assert call(controller.step, StepSimulation.Request()).result.result == Result.RESULT_OK
    assert twin.twin.sim.step_count == 10  # steps defaults to 1

    assert state(S.STATE_PLAYING).result == Result.RESULT_OK
    refused = call(controller.step, StepSimulation.Request(steps=10)).result
    assert refused.result == Result.RESULT_OPERATION_FAILED
    assert "playing: it steps only while paused" in refused.error_message
    assert state(S.STATE_STOPPED).result == Result.RESULT_OK
    refused = call(controller.step, StepSimulation.Request(steps=10)).result
    assert refused.result == Result.RESULT_OPERATION_FAILED and "stopped" in \
        refused.error_message
    assert twin.twin.sim.step_count == 0  # stopped: reset, and not stepped

    # ~/pause and ~/reset work as before, and on the same state
    assert call(controller.pause, SetBool.Request(data=False)).success
    assert current_state(call, controller) == S.STATE_PLAYING
    assert call(controller.pause, SetBool.Request(data=True)).success
    assert current_state(call, controller) == S.STATE_PAUSED
    assert call(controller.step, StepSimulation.Request(steps=3)).result.result == \
        Result.RESULT_OK
    resets = twin.twin.resets
    assert call(controller.trigger_reset, Trigger.Request()).success
    assert twin.twin.resets == resets + 1 and current_state(call, controller) == S.STATE_PAUSED


def free_run_frames(n: int) -> list:
    """The first ``n`` frames of a free run of the node's scene (standard, 30 Hz)."""
    twin = Twin(with_drive(Scene.from_yaml(find_scene("standard")), 0.0075, 5.0),
                publish_rate=30.0, drift_window=5.0)
    return [twin.advance_frame() for _ in range(n)]


def test_lockstep_is_bit_exact_against_a_free_run_and_verifies(rig):
    """Issue 26, item 4: a paused twin stepped 100 times by k = 1000 steps (not a whole frame:
    3333 or 3334) to 1 s; after each reply /clock stands exactly k dt further (integer ns); the
    30 frames that fell due are those of a free run to the same time, bit for bit; the
    recording re-runs through the engine with 0 m."""
    twin, controller, spin_until, call, _ = rig(start_paused=True)
    k = 1000
    spin_until(lambda: controller.clocks == [0])
    for i in range(1, 101):
        reply = call(controller.step, StepSimulation.Request(steps=k)).result
        assert reply.result == Result.RESULT_OK, reply.error_message
        spin_until(lambda: controller.clocks[-1] == i * k * DT_NS)
    spin_until(lambda: len(controller.poses) == 30)
    reference = free_run_frames(30)
    assert [ma.nanoseconds(p.header.stamp) for p in controller.poses] == \
        [f.stamp_ns for f in reference]
    # /clock: each request's end (waited for above) and frame ends in between (keep last 1:
    # a reader may miss one of two published at once), never back
    clocks = controller.clocks
    ends = set(range(0, 10**9 + 1, k * DT_NS))
    assert np.all(np.diff(clocks) > 0) and ends <= set(clocks)
    assert set(clocks) <= ends | {f.stamp_ns for f in reference}
    for msg, frame in zip(controller.poses, reference):
        xy = np.array([[p.position.x, p.position.y] for p in msg.poses])
        assert np.array_equal(xy, frame.positions)  # to the last bit
    assert np.array_equal(twin.twin.sim.positions, reference[-1].positions)
    twin.close_recording()
    out = subprocess.run([sys.executable, "-m", "sawtooth_twin.cli", "verify",
                          str(twin.recorder.path)], capture_output=True, text=True, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("30 frames, 0 commands") and "difference 0 m" in out.stdout
    assert reproduce(twin.recorder.path).max_difference == 0.0


def test_commands_between_steps_apply_from_the_next_step_and_replay_exactly(rig):
    twin, controller, spin_until, call, _ = rig(start_paused=True)
    amplitude = controller.create_publisher(Float64, "shaker/amplitude", qos.COMMAND)
    for value in (0.004, 0.012, 0.002):
        assert call(controller.step, StepSimulation.Request(steps=2500)).result.result == \
            Result.RESULT_OK
        spin_until(lambda: amplitude.get_subscription_count() > 0)
        amplitude.publish(Float64(data=value))
        spin_until(lambda: twin.twin.sim.drive.amplitude == value)
    assert call(controller.step, StepSimulation.Request(steps=5000)).result.result == \
        Result.RESULT_OK
    twin.close_recording()
    c = reproduce(twin.recorder.path)
    assert c.commands == 3 and c.frames == 3 and c.max_difference == 0.0


def test_simulate_steps_feedback_as_it_goes_and_cancel_between_slices(rig):
    twin, controller, spin_until, call, state = rig(start_paused=True)

    def send(steps: int, feedback: list):
        assert controller.simulate.wait_for_server(timeout_sec=30)
        sent = controller.simulate.send_goal_async(
            SimulateSteps.Goal(steps=steps), feedback_callback=lambda m: feedback.append(
                (m.feedback.completed_steps, m.feedback.remaining_steps)))
        spin_until(sent.done)
        goal = sent.result()
        assert goal.accepted
        return goal

    def finish(goal):
        result = goal.get_result_async()
        spin_until(result.done)
        return result.result()

    feedback: list = []
    done = finish(send(12_345, feedback))
    assert done.status == GoalStatus.STATUS_SUCCEEDED
    assert done.result.result.result == Result.RESULT_OK
    assert twin.twin.sim.step_count == 12_345
    # feedback as it went (the feedback topic keeps the last 10, and rclpy's client drops
    # what comes after the result: not every slice's is seen)
    completed = [c for c, _ in feedback]
    assert completed and all(c + r == 12_345 for c, r in feedback)
    assert np.all(np.diff(completed) > 0) and completed[0] < 12_345
    spin_until(lambda: controller.clocks[-1] == 12_345 * DT_NS)

    feedback = []
    goal = send(10**9, feedback)  # 10^4 s of simulated time: cancelled long before
    spin_until(lambda: len(feedback) >= 3)
    cancel = goal.cancel_goal_async()
    spin_until(cancel.done)
    done = finish(goal)
    assert done.status == GoalStatus.STATUS_CANCELED
    ran = twin.twin.sim.step_count - 12_345
    assert f"cancelled after {ran} of {10**9} steps" in done.result.result.error_message
    assert feedback[-1][0] <= ran < 10**9
    assert current_state(call, controller) == S.STATE_PAUSED

    assert state(S.STATE_PLAYING).result == Result.RESULT_OK
    done = finish(send(100, []))  # not paused: accepted, then aborted with the standard's code
    assert done.status == GoalStatus.STATUS_ABORTED
    assert done.result.result.result == Result.RESULT_OPERATION_FAILED


def test_playing_or_resetting_ends_the_steps_still_queued(rig):
    twin, controller, spin_until, call, state = rig(start_paused=True)
    assert controller.step.wait_for_service(timeout_sec=30)
    for interrupt, why in ((lambda: call(controller.trigger_reset, Trigger.Request()), "reset at"),
                           (lambda: state(S.STATE_PLAYING), "set to playing")):
        long = controller.step.call_async(StepSimulation.Request(steps=10**9))
        start = twin.twin.sim.step_count
        spin_until(lambda: twin.twin.sim.step_count > start)
        interrupt()
        spin_until(long.done)
        result = long.result().result
        assert result.result == Result.RESULT_OPERATION_FAILED
        assert "interrupted after" in result.error_message and why in result.error_message


def test_quitting_closes_the_recording_and_exits_0(context, tmp_path):
    mcap = tmp_path / "q.mcap"
    proc = subprocess.Popen([sys.executable, "-m", "sawtooth_twin.ros.node", "--ros-args", "-r",
                             "__ns:=/quitter", "-r", "/clock:=clock", "-p", "start_paused:=true",
                             "-p", f"record:={mcap}"], cwd=ROOT, env=dict(os.environ),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    client_node = Node("quit_client", namespace="/quitter", context=context)
    ex = SingleThreadedExecutor(context=context)
    ex.add_node(client_node)
    try:
        client = client_node.create_client(SetSimulationState, "set_simulation_state")
        assert client.wait_for_service(timeout_sec=120)
        # a request that changes nothing first, asked again until answered: a service found is
        # not yet matched both ways (a loaded host), and a reply sent before that is lost,
        # which must not happen to the quit, whose node is gone after its reply
        end = time.monotonic() + 60
        while True:
            probe = client.call_async(SetSimulationState.Request(state=S(state=S.STATE_PAUSED)))
            answer_by = time.monotonic() + 2.0
            while not probe.done() and time.monotonic() < answer_by:
                ex.spin_once(timeout_sec=0.05)
            if probe.done():
                break
            assert time.monotonic() < end, "set_simulation_state never answered"
        assert probe.result().result.result == SetSimulationState.Response.ALREADY_IN_TARGET_STATE
        future = client.call_async(SetSimulationState.Request(state=S(state=S.STATE_QUITTING)))
        end = time.monotonic() + 60
        while not future.done():
            assert time.monotonic() < end
            ex.spin_once(timeout_sec=0.05)
        assert future.result().result.result == Result.RESULT_OK
        out = proc.communicate(timeout=60)[0]
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
        ex.shutdown()
        client_node.destroy_node()
    assert proc.returncode == 0, out
    assert "quitting at t = 0.000000 s" in out and "recording closed" in out
    with Recording(mcap) as rec:
        assert not rec.cut_short and rec.index.counts is not None


def test_a_qos_override_makes_the_cloud_reliable_for_a_recorder(rig):
    twin, controller, spin_until, _, _ = rig(**{
        "qos_overrides.{ns}/particles/cloud.publisher.reliability": "reliable"})
    ns = twin.get_namespace()
    clouds: list = []
    controller.create_subscription(PointCloud2, "particles/cloud", clouds.append, RELIABLE)
    spin_until(lambda: len(clouds) >= 5)
    offered = {t: [i.qos_profile.reliability
                   for i in controller.get_publishers_info_by_topic(f"{ns}/{t}")]
               for t in ("particles/cloud", "particles", "drift_speed/stamped")}
    assert offered == {"particles/cloud": [ReliabilityPolicy.RELIABLE],
                       "particles": [ReliabilityPolicy.RELIABLE],  # the rig's override
                       "drift_speed/stamped": [ReliabilityPolicy.RELIABLE]}
    assert qos.STREAM.reliability == ReliabilityPolicy.BEST_EFFORT  # the table's is untouched
    assert twin.get_parameter(f"qos_overrides.{ns}/particles/cloud.publisher.reliability") \
        .value == "reliable"


def test_without_an_override_the_cloud_stays_best_effort(rig):
    twin, controller, spin_until, _, _ = rig()
    ns = twin.get_namespace()
    clouds: list = []
    controller.create_subscription(PointCloud2, "particles/cloud", clouds.append, RELIABLE)
    spin_until(lambda: len(controller.poses) >= 10)
    assert clouds == []  # a reliable reader is incompatible with the sensor-data default
    info = controller.get_publishers_info_by_topic(f"{ns}/particles/cloud")
    assert [i.qos_profile.reliability for i in info] == [ReliabilityPolicy.BEST_EFFORT]


@pytest.mark.parametrize("policy,value", [("reliability", "sometimes"), ("depth", "deep"),
                                          ("durability", "forever")])
def test_a_bad_qos_override_is_refused_naming_it(context, policy, value):
    name = f"qos_overrides./particles/cloud.publisher.{policy}"
    with pytest.raises(ParameterRefused, match=rf"parameter {name} = '{value}'.*allowed"):
        TwinNode(context=context, parameter_overrides=[Parameter(name, value=value)])


def docs_example() -> tuple[list[str], str]:
    """The twin's command line (its arguments after ``twin_node``) and the Python block of
    docs/ros.md's "Driving the twin from a test or a controller"."""
    text = (ROOT / "docs" / "ros.md").read_text()
    section = text[text.index("## Driving the twin from a test or a controller"):]
    sh = re.search(r"```sh\n(.*?)```", section, re.DOTALL).group(1)
    python = re.search(r"```python\n(.*?)```", section, re.DOTALL).group(1)
    program, *args = shlex.split(sh)
    assert program == "twin_node"
    return args, python


def test_the_docs_lockstep_example_runs_as_written(tmp_path):
    args, python = docs_example()
    ns = "/docs_example"  # the example's names are relative: run both in a namespace
    args = [a.replace("qos_overrides./", f"qos_overrides.{ns}/") for a in args]
    twin = subprocess.Popen([sys.executable, "-m", "sawtooth_twin.ros.node", *args, "-r",
                             f"__ns:={ns}", "-r", "/clock:=clock"], cwd=ROOT,
                            env=dict(os.environ), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    script = tmp_path / "lockstep.py"
    script.write_text(python)
    try:
        run = subprocess.run([sys.executable, str(script), "--ros-args", "-r", f"__ns:={ns}"],
                             capture_output=True, text=True, cwd=ROOT, timeout=300)
    finally:
        twin.send_signal(signal.SIGINT)
        out = twin.communicate(timeout=60)[0]
    assert run.returncode == 0, run.stderr
    assert twin.returncode == 0, out
    stamps = [int(line.split()[0]) for line in run.stdout.splitlines()]
    assert stamps == [10_000_000 * k for k in range(1, 11)]  # a frame per request, exactly
