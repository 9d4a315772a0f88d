# SPDX-License-Identifier: MIT
"""``sawtooth-twin demo`` (what ``make run`` runs): the twin and a shaker commander as two ROS 2
processes, a recording under ``runs/``, its rerun conversion, and the drift speed it shows.

The two nodes talk over a real DDS graph on this machine only (a random domain unless
ROS_DOMAIN_ID is set). The twin runs as fast as it can (real_time_factor 0) and the commander
follows its clock, so the profile's times are simulated seconds. Both run as one rig would among
several in a domain: in one namespace (``--namespace``, default the root), with ``/clock``
remapped into it (``-r /clock:=clock``: ``/rig1/clock``; in the root namespace plain ``/clock``).
"""
from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from ..dependencies import require
from ..resources import find_profile
from .node import spawn_viewer


def _ros_env() -> dict[str, str]:
    env = dict(os.environ)
    env.setdefault("ROS_DOMAIN_ID", str(random.randint(1, 101)))
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    env.setdefault("RERUN_TELEMETRY_ENABLED", "false")
    return env


def drift_series(mcap: Path, *, warn=None
                 ) -> tuple[np.ndarray, np.ndarray, list[tuple[float, str, float]]]:
    """From a recording: drift_speed times [s] and values [m/s], and the commands received
    (time [s], name, value). ``warn``: where the reader's warnings go (default stderr)."""
    # mcap and the ROS interface load only for the demo
    from ..recording.reader import Recording
    from ..ros.interface import DRIVE_TOPICS, TOPICS

    drift = "/" + TOPICS["drift"].name
    drive = {"/" + TOPICS[name].name: name for name in DRIVE_TOPICS}
    times, values, commands = [], [], []
    with Recording(mcap, **({} if warn is None else {"warn": warn})) as rec:
        wanted = [t for t in rec.index.topics() if t.endswith((drift, *drive))]
        for _, channel, message, msg in rec.messages(wanted):
            if channel.topic.endswith(drift):
                times.append(message.log_time * 1e-9)
                values.append(msg.data)
            else:
                name = next(n for suffix, n in drive.items() if channel.topic.endswith(suffix))
                commands.append((message.log_time * 1e-9, name, msg.data))
    return np.array(times), np.array(values), commands


def play_when_commanded(twin: subprocess.Popen, commander: subprocess.Popen, namespace: str,
                        env: dict[str, str], at_start: int = 0,
                        timeout: float = 600.0) -> int | None:
    """Play the twin (started paused) once it serves, the commander publishes on its shaker
    topics and the twin has received the ``at_start`` commands of the profile at t = 0 (its
    /diagnostics count them): at real_time_factor 0 a twin that ran from its start would be
    seconds of simulated time ahead of a commander still starting, and a commander's publisher
    on the graph is not yet a command received (seen under load: a 3 s demo over before the
    first command arrived). None once it plays; the twin's exit status if it ended first."""
    # rclpy only for the demo, which talks to the twin it started
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from std_srvs.srv import SetBool

    import msg_adapters as ma

    from ..ros.interface import DRIVE_TOPICS, TOPICS

    os.environ.update({k: env[k] for k in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE")})
    context = Context()
    rclpy.init(context=context)
    node = rclpy.create_node("demo", namespace=namespace or "/", context=context)
    pause = node.create_client(SetBool, "sawtooth_twin/pause")
    topics = [node.resolve_topic_name(TOPICS[name].name) for name in DRIVE_TOPICS]
    twin_name = node.resolve_topic_name("sawtooth_twin")  # the twin's full name: its status's
    heard = [0]

    def on_status(msg: DiagnosticArray) -> None:
        for st in ma.diagnostic_statuses(msg):
            if st.name == twin_name and "commands_received" in st.values:
                heard[0] = max(heard[0], int(st.values["commands_received"]))

    node.create_subscription(DiagnosticArray, TOPICS["diagnostics"].name, on_status,
                             TOPICS["diagnostics"].qos)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    try:
        give_up = time.monotonic() + timeout
        while not (pause.service_is_ready()
                   and all(node.count_publishers(t) > 0 for t in topics)
                   and heard[0] >= at_start):
            if twin.poll() is not None:
                return twin.returncode
            if commander.poll() is not None or time.monotonic() > give_up:
                print("sawtooth-twin demo: the commander is not on the graph "
                      f"({'exited' if commander.poll() is not None else 'timed out'}); "
                      "playing the twin without it", file=sys.stderr)
                break
            executor.spin_once(timeout_sec=0.05)
        future = pause.call_async(SetBool.Request(data=False))
        executor.spin_until_future_complete(future, timeout_sec=60)
        return None
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def rig_arguments(namespace: str) -> list[str]:
    """The ROS arguments that put one node into a rig: its namespace and the rig's clock."""
    return (["-r", f"__ns:={namespace}"] if namespace else []) + ["-r", "/clock:=clock"]


LIVE_HINT = ("make run-live   (the same demo at real time, streamed to a rerun viewer as it "
             "runs; headless: sawtooth-twin demo --rerun URL of a rerun server)")


def run_demo(*, scene: str, profile: str, duration: float, out: Path,
             namespace: str = "", rerun: str = "", real_time_factor: float = 0.0) -> int:
    """Run the twin and a shaker commander over ROS 2 for ``duration`` [s], recording into ``out``,
    then convert the recording for rerun; the exit status. ``rerun``: also stream the run live
    to the rerun viewer at this URL; ``real_time_factor``: 0, as fast as it can."""
    require("rerun")  # the demo ends with the rerun conversion: say so before it starts
    out.mkdir(parents=True, exist_ok=True)
    stamp = time.strftime("%Y%m%d-%H%M%S")
    mcap = out / f"twin-{stamp}.mcap"
    env = _ros_env()
    py = sys.executable
    from ..ros.profiles import load_profile  # the demo's own dependencies, when it runs

    # a bad profile fails here, before anything starts
    at_start = sum(c.time <= 0 for c in load_profile(find_profile(profile)))
    twin = subprocess.Popen(
        [py, "-m", "sawtooth_twin.ros.node", "--ros-args", *rig_arguments(namespace),
         "-p", f"scene:={scene}",
         "-p", f"duration:={duration}", "-p", f"record:={mcap}",
         "-p", f"real_time_factor:={real_time_factor}", "-p", "start_paused:=true",
         *(["-p", f"rerun:={rerun}"] if rerun else [])], env=env)
    commander = subprocess.Popen(
        [py, "-m", "sawtooth_twin.ros.commander", "--ros-args", *rig_arguments(namespace),
         "-p", f"profile:={profile}",
         "-p", "use_sim_time:=true"], env=env)
    try:
        status = play_when_commanded(twin, commander, namespace, env, at_start)
        if status is None:
            status = twin.wait()
    finally:
        commander.send_signal(signal.SIGINT)
        try:
            commander.wait(timeout=10)
        except subprocess.TimeoutExpired:
            commander.kill()
    from ..ros.record_file import RECORDING_FAILED  # the demo's own dependencies, as it runs
    if status == RECORDING_FAILED:
        print(f"sawtooth-twin demo: the twin ran, but its recording stopped (its ERROR line "
              f"says why and what is kept): sawtooth-twin recover {mcap}", file=sys.stderr)
        return status
    if status != 0:
        print(f"sawtooth-twin demo: the twin exited with status {status}", file=sys.stderr)
        return status

    # mcap and rerun load only for the demo
    from ..recording.reader import RecordingError
    from ..recording.replay import replay
    rrd = mcap.with_suffix(".rrd")
    try:
        replayed = replay(mcap, rrd=rrd, progress=False)
        # the replay has warned of any damaged part already: not twice
        times, drift, commands = drift_series(mcap, warn=lambda line: None)
    except RecordingError as exc:    # the reader's and the replay's (a ReplayError is one)
        print(f"sawtooth-twin demo: {exc}", file=sys.stderr)
        return 2
    print(f"\nrecording  {mcap}{replayed.note}\nrerun      {rrd}   (view: rerun {rrd})")
    print(f"live       streamed to {rerun}" if rerun else f"live       {LIVE_HINT}")
    print(f"domain     ROS_DOMAIN_ID={env['ROS_DOMAIN_ID']}, commands received: "
          + ", ".join(f"{name} {value:g} at {t:.3f} s" for t, name, value in commands))
    # the drift just before each change of drive, and at the end
    ends = sorted({t for t, _, _ in commands if t > 0} | {times[-1]}) if len(times) else []
    for t_end in ends:
        k = np.searchsorted(times, t_end, side="right") - 1
        if k >= 0:
            print(f"drift      {drift[k] * 1e3:8.3f} mm/s at t = {times[k]:.2f} s "
                  f"(mean v_y over the preceding drift window; negative: towards -y)")
    return 0


def add_parser(sub) -> None:
    """Register ``sawtooth-twin demo``."""
    p = sub.add_parser("demo", help="twin + shaker commander over ROS 2, recorded and "
                                    "converted for rerun (make run)")
    p.add_argument("--scene", default="standard", help="scene (default: standard)")
    p.add_argument("--profile", default="step", help="drive profile in config/commands "
                                                      "(default: step)")
    p.add_argument("--duration", type=float, default=12.0, help="simulated seconds (12)")
    p.add_argument("--out", type=Path, default=Path("runs"), help="folder (default: runs/)")
    p.add_argument("--namespace", default="",
                   help="run the rig in this namespace, e.g. /rig1 (default: the root)")
    p.add_argument("--real-time-factor", type=float, default=0.0,
                   help="simulated seconds per wall second (default 0: as fast as it can)")
    live = p.add_mutually_exclusive_group()
    live.add_argument("--rerun", default="", metavar="URL",
                      help="stream the run live to the rerun viewer or server at URL")
    live.add_argument("--rerun-spawn", action="store_true",
                      help="open a rerun viewer and stream the run to it live")
    p.set_defaults(func=_run)


def _run(a) -> int:
    rerun = spawn_viewer("sawtooth-twin demo") if a.rerun_spawn else a.rerun
    if rerun is None:
        return 2
    return run_demo(scene=a.scene, profile=a.profile, duration=a.duration, out=a.out,
                    namespace=a.namespace, rerun=rerun, real_time_factor=a.real_time_factor)

