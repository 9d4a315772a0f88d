# SPDX-License-Identifier: MIT
"""twin_node is ready when it says so: with an empty cache it compiles its engine first, says so
in its log and in /diagnostics ("starting"), and only then serves its parameters, topics and
services, so a call made as soon as a service shows up is answered at once."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.srv import GetParameters
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

from sawtooth_twin.ros.interface import TOPICS
from tests.support import ROOT

pytestmark = pytest.mark.ros  # a real ROS 2 graph
ANSWERED_WITHIN = 2.0  # [s wall] from the service's appearance to its answer
# A small scene (spheres on an open plate): its kernel compiles in a fraction of the standard
# scene's time, and the start is the same whatever the scene
SCENE = """
particles: {radius: 0.006, density: 7870.0, positions: [[0.0, 0.0], [0.013, 0.0]]}
contacts: {particle: {k_n: 1.0e4, gamma_n: 5.0e3}}
drive: {amplitude: 0.0075, frequency: 5.0}
integrator: {method: gear5, dt: 1.0e-5}
"""


def cold_twin(tmp_path, namespace: str, *ros_args: str) -> subprocess.Popen:
    """twin_node of the small scene with an empty cache (its engine compiles)."""
    (tmp_path / "small.yaml").write_text(SCENE)
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache"), "PYTHONPATH": str(ROOT)}
    env.pop("NUMBA_CACHE_DIR", None)
    return subprocess.Popen([sys.executable, "-m", "sawtooth_twin.ros.node", "--ros-args",
                             "-r", f"__ns:={namespace}", "-p", f"scene:={tmp_path}/small.yaml",
                             *ros_args], cwd=ROOT, env=env, stderr=subprocess.PIPE, text=True)


def test_a_parameter_call_made_as_soon_as_the_service_appears_is_answered(tmp_path):
    twin = cold_twin(tmp_path, "/cold", "-p", "real_time_factor:=0")
    ctx = Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node("cold_probe", context=ctx)
    statuses = []
    node.create_subscription(
        DiagnosticArray, "/diagnostics", lambda m: statuses.extend(
            (time.monotonic(), s.message) for s in m.status if s.name == "/cold/sawtooth_twin"),
        TOPICS["diagnostics"].qos)
    client = node.create_client(GetParameters, "/cold/sawtooth_twin/get_parameters")
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    try:
        give_up = time.monotonic() + 600
        while not client.service_is_ready():
            assert twin.poll() is None, f"twin_node exited with status {twin.returncode}"
            assert time.monotonic() < give_up, "no parameter service within 600 s"
            executor.spin_once(timeout_sec=0.01)
        appeared = time.monotonic()
        future = client.call_async(GetParameters.Request(names=["scene"]))
        while not future.done() and time.monotonic() - appeared < 60:
            executor.spin_once(timeout_sec=0.01)
        answered = time.monotonic() - appeared
        assert future.done() and answered < ANSWERED_WITHIN, f"answered after {answered:.1f} s"
        assert future.result().values[0].string_value == f"{tmp_path}/small.yaml"
        # 'starting' until it is ready, then never again (the service may be seen a moment
        # after the first 'running' status: discovery of a service is not instant)
        messages = [message for _, message in statuses]
        ready = next((k for k, m in enumerate(messages) if not m.startswith("starting")),
                     len(messages))
        assert any("compiling the engine for this scene" in m for m in messages[:ready]), \
            messages   # ('building the engine' before the scene's kernel is looked up)
        assert not any(m.startswith("starting") for m in messages[ready:]), messages
        assert all(t < appeared for t, _ in statuses[:ready])
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
        twin.send_signal(signal.SIGTERM)
        log = twin.communicate(timeout=60)[1]
    assert twin.returncode == 0, log
    assert "compiling the engine for this scene: first run on this machine, about" in log
    assert "ready (built in" in log and "Traceback" not in log


def test_a_signal_while_the_engine_compiles_stops_the_program_cleanly(tmp_path):
    twin = cold_twin(tmp_path, "/stopped_cold")
    line = twin.stderr.readline()  # the compile notice: the build thread is at work
    assert "compiling the engine for this scene" in line, line
    twin.send_signal(signal.SIGINT)
    log = line + twin.communicate(timeout=60)[1]
    assert twin.returncode == 0 and "SIGINT: stopping" in log and "Traceback" not in log, log
    assert "ready" not in log
