# SPDX-License-Identifier: MIT
"""The twin node: an rclpy Node around :class:`~sawtooth_twin.ros.twin.Twin`; no physics here.

Subscribes ``shaker/amplitude`` [m] and ``shaker/frequency`` [Hz] (std_msgs/Float64, reliable);
publishes ``particles`` (PoseArray) and ``particles/cloud`` (PointCloud2) with sensor-data QoS,
``drift_speed`` (Float64 [m/s]) and ``drift_speed/stamped`` (TwistStamped), ``channel/markers``
(MarkerArray, transient local), ``/tf_static`` (fixed_frame_id -> frame_id), ``/clock`` and
``/diagnostics``; serves ``~/reset`` (std_srvs/Trigger) and ``~/pause`` (std_srvs/SetBool).
Names, types and QoS are the table ``interface.TOPICS``. Every message is stamped with the
twin's simulated clock. Relative names, so a namespace works;
several rigs in one domain also remap ``/clock`` into their namespace (``-r /clock:=clock``,
for every node of the rig, sim-time nodes included). Diagnostics carry the node's fully
qualified name as status name and its namespace as hardware id; ``frame_id`` names the frame.
With ``record`` set, every message it publishes and every command it receives goes to an MCAP
file in rosbag2's conventions (``ros/recorder.py``), log time = simulated time. With ``rerun``
set, the same messages also go to a live rerun stream (``viz/live.py``), which never blocks the
node and counts what it drops in the diagnostics.

Parameters (``parameters.py``): every float parameter also takes an integer (``-p
duration:=5``), at start and at run time. A value out of range at start ends the node with exit
status 2 and one line naming the parameter and its range; at run time it is refused with a
warning, a WARN diagnostic and a count in ``rejected_inputs``. ``amplitude`` and ``frequency``
always show the drive in force, also after a command on the shaker topics.

A recording that fails (a full disk, an I/O error, its folder removed) never stops the twin:
the recorder keeps what is complete, one ERROR line names the file, the cause, the messages
kept and ``sawtooth-twin recover FILE``, ``/diagnostics`` is ERROR "recording stopped: ..."
from then on, the twin goes on simulating and publishing, and the program ends with exit status
:data:`RECORDING_FAILED` (3) instead of 0. ``/diagnostics`` also counts the shaker commands
received and dropped per second (``input_pressure.py``) and says when they are why the twin is
behind its real-time factor.

The class is thin: its parts are ``parameters.py`` (the table, declaring, the pre-set check),
``outputs.py`` (topics, recording, live stream), ``diagnostics.py`` (the status it reports),
``pacing.py`` (frames against the wall clock) and ``services.py`` (requests onto the node's
operations :meth:`TwinNode.reset` and :meth:`TwinNode.pause`).

Run: ``twin_node --ros-args --params-file config/twin.yaml`` or ``sawtooth-twin node``.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.parameter_service import ParameterService
from rclpy.task import Future
from std_msgs.msg import Float64

import msg_adapters as ma

from .. import __version__
from ..dependencies import MissingDependency
from ..engine.scene import Scene
from ..engine.simulator import compile_notice
from ..errors import SceneError, SimulationUnstable
from ..resources import find_scene
from .commands import CommandRejected
from .diagnostics import HEARTBEAT_PERIOD, Health
from .interface import DRIVE_TOPICS, TOPICS
from .main import destroyed_on_error, run
from .outputs import Outputs
from .pacing import MAX_TICK, Pacer
from .parameters import ParameterGate, ParameterRefused, declare_parameters
from .record_file import RECORDING_FAILED
from .run_state import RunState, check_transition
from .services import create_services, set_bool, trigger
from .simulation_services import SimulationStandard
from .startup import BackgroundBuild
from .twin import Twin, with_drive


class TwinNode(Node):
    """The digital twin (see the module docstring). ``finished`` completes when ``duration``
    is reached; the caller then destroys the node (which closes the recording)."""

    def __init__(self, node_name: str = "sawtooth_twin", *, background: bool = False,
                 **kwargs) -> None:
        """The node of ``scene`` and the other parameters. With ``background`` (``twin_node``)
        the twin is built in a worker thread (``startup.py``) and the topics, services and
        parameter services come up when it is: ``ready`` completes then, and errors of the
        build are raised in the node's executor; without, all of it is done here."""
        # rclpy would serve the parameters from now on; they are served once the twin is built
        super().__init__(node_name, start_parameter_services=False, **kwargs)
        self.outputs: Outputs | None = None  # what destroy_node closes
        self.ready = Future()
        self.starting: BackgroundBuild | None = None
        with destroyed_on_error(self):  # e.g. a refused parameter, a signal while starting
            values = declare_parameters(self)
            scene_path = find_scene(values["scene"])
            scene_text = scene_path.read_text()
            scene = with_drive(Scene.from_yaml_text(scene_text, source=str(scene_path)),
                               values["amplitude"], values["frequency"])
            self.duration = values["duration"]
            self.frame_id = values["frame_id"]
            if values["fixed_frame_id"] == self.frame_id:
                raise ParameterRefused(f"parameters fixed_frame_id and frame_id are both "
                                       f"{self.frame_id!r}: allowed two different frames")
            self.fixed_frame_id = values["fixed_frame_id"]
            self.finished = Future()
            self.run_state = RunState.PAUSED if values["start_paused"] else RunState.PLAYING
            self.health = Health()

            def build() -> Twin:
                return Twin(scene, publish_rate=values["publish_rate"],
                            drift_window=values["drift_window"], on_compile=self._compiling)

            def start(twin: Twin) -> None:
                self._start(twin, values, scene_path, scene_text)

            if background:
                self.starting = BackgroundBuild(self, build, start)
            else:
                start(build())

    def _compiling(self, seconds: float) -> None:
        """The twin's kernel compiles (first run of this scene shape here): say so."""
        notice = compile_notice(seconds)
        self.get_logger().info(notice)
        if self.starting is not None:
            self.starting.message = f"starting: {notice}"

    def _start(self, twin: Twin, values: dict, scene_path: Path, scene_text: str) -> None:
        """With the twin built: its pacing, topics, services, parameter services, recording and
        live stream, the first messages and the timers; ``ready`` completes."""
        self.twin = twin
        self.pacer = Pacer(twin, values["real_time_factor"])
        self.gate = ParameterGate(self._reject)
        scene = twin.scene
        self.outputs = Outputs(self, self._on_command, frame_id=self.frame_id,
                               radius=scene.particles.radius, tracers=twin.sim.tracers.copy(),
                               on_recording_failed=self._on_recording_failed)
        self.simulation = SimulationStandard(self)
        create_services(self, {"reset": trigger(self.reset), "pause": set_bool(self.pause),
                               **self.simulation.handlers})
        self.add_pre_set_parameters_callback(self.gate.before)
        self.add_on_set_parameters_callback(self._on_parameters)
        self._parameter_service = ParameterService(self)

        if values["rerun"]:
            self.outputs.open_live(values["rerun"], name=self.get_fully_qualified_name(),
                                   velocities=values["rerun_velocities"], scene_yaml=scene_text)
        if values["record"]:
            self.outputs.open_recording(values["record"], overwrite=values["overwrite"],
                                        metadata=self._recording_metadata(scene_text,
                                                                          scene_path))
        now = twin.time_ns
        self.outputs.publish_static_transform(self.fixed_frame_id, now)
        self.outputs.publish_markers(twin.sim.geometry, now)
        if self.paused:  # start_paused: sim-time nodes see where the twin stands
            self.publish_clock()
        # Both timers run on the steady clock: the twin makes simulated time itself.
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._timer = self.create_timer(self.pacer.tick_period(), self._tick, clock=steady)
        self._heartbeat = self.create_timer(HEARTBEAT_PERIOD, self._on_heartbeat, clock=steady)
        built = f" (built in {self.starting.seconds:.1f} s)" if self.starting else ""
        self.get_logger().info(
            f"ready{built}: twin of {scene_path} ({scene.particles.count} spheres, "
            f"{scene.integrator.method} dt = {scene.integrator.dt:g} s) at "
            f"{twin.publish_rate:g} Hz, real-time factor "
            f"{self.pacer.real_time_factor:g}, frame {self.frame_id}, clock on "
            f"{self.outputs.topic_names['clock']}"
            + (f", recording to {self.recorder.path}" if self.recorder else "")
            + (f", streaming to rerun at {self.live.url}" if self.live else ""))
        self.ready.set_result(True)

    @property
    def paused(self) -> bool:
        """Not playing: paused, or stopped."""
        return self.run_state is not RunState.PLAYING

    @property
    def recorder(self):
        """The MCAP recorder (``recorder.McapRecorder``), or None when not recording."""
        return self.outputs.recorder if self.outputs is not None else None

    @property
    def live(self):
        """The live rerun stream (``viz.live.LiveStream``), or None when not streaming."""
        return self.outputs.live if self.outputs is not None else None

    @property
    def exit_status(self) -> int:
        """What the program ends with: RECORDING_FAILED when the recording stopped on a write
        error, else 0."""
        failed = self.outputs is not None and self.outputs.recording_failure is not None
        return RECORDING_FAILED if failed else 0

    @property
    def rejections(self) -> int:
        """Refused inputs (commands and parameter updates) so far."""
        return self.health.rejections

    def _recording_metadata(self, scene_text: str, scene_path: Path) -> dict[str, str]:
        """The recording's sawtooth_twin metadata: what a replay needs to rebuild the twin."""
        return {"scene_yaml": scene_text, "scene_path": str(scene_path),
                "radius": repr(self.outputs.radius), "frame_id": self.frame_id,
                "version": __version__, "amplitude": repr(self.twin.sim.drive.amplitude),
                "frequency": repr(self.twin.sim.drive.frequency),
                "publish_rate": repr(self.twin.publish_rate), "namespace": self.get_namespace()}

    # ------------------------------------------------------------------ closing
    def close_recording(self) -> None:
        """Close the MCAP recording, if one is open, and log where it is."""
        self.outputs.close_recording()

    def close(self) -> None:
        """Stop the timers, close the recording (logging it) and the live stream; the node
        stays alive (its last log lines can still reach /rosout). Closing twice does nothing
        more."""
        if self.starting is not None:
            self.starting.cancel()
        for timer in (getattr(self, "_timer", None), getattr(self, "_heartbeat", None)):
            if timer is not None:
                timer.cancel()
        if self.outputs is not None:
            self.outputs.close_recording()
            self.outputs.close_live()

    def destroy_node(self) -> None:
        """:meth:`close`, then destroy the node: in this order, so that nothing publishes into
        a context that is going away."""
        self.close()
        if getattr(self, "simulation", None) is not None:
            self.simulation.destroy()  # rclpy destroys the services with the node, not actions
        super().destroy_node()

    # ------------------------------------------------------------------ diagnostics
    def _publish_diagnostics(self, level: str, message: str) -> None:
        level, message = self.health.standing(level, message)
        values = self.health.values(self.twin, paused=self.paused,
                                    real_time_factor=self.pacer.real_time_factor,
                                    live=self.live, recorder=self.recorder)
        ns = self.twin.time_ns
        msg = ma.diagnostic_array([ma.Status(name=self.get_fully_qualified_name(), level=level,
                                             message=message,
                                             hardware_id=self.get_namespace(),
                                             values=values)], stamp_ns=ns)
        self.outputs.publish("diagnostics", msg, ns)

    def _routine_diagnostics(self) -> None:
        clock_topic = self.outputs.topic_names["clock"]
        self._publish_diagnostics(*self.health.routine(
            self.twin, paused=self.paused, real_time_factor=self.pacer.real_time_factor,
            live=self.live, clock_topic=clock_topic,
            clocks=lambda: self.count_publishers(clock_topic), standing=self.run_state.value))

    def _on_recording_failed(self, failure) -> None:
        """The recording stopped (the ERROR line is logged): ERROR diagnostics from now on."""
        self.health.recording_stopped = failure.reason
        self._publish_diagnostics("ERROR", f"t = {self.twin.time:.6f} s: the twin runs on")

    def _on_heartbeat(self) -> None:
        if self.health.heartbeat_due(self.paused or self.twin.unstable is not None):
            self._routine_diagnostics()

    # ------------------------------------------------------------------ stepping
    def _tick(self) -> None:
        if self.simulation.busy:  # lockstep requests: only while paused, as fast as it can
            self.simulation.run(time.monotonic() + MAX_TICK)
            return
        if self.paused or self.twin.unstable is not None or self.finished.done():
            return
        self.pacer.start_once()
        if self.pacer.real_time_factor <= 0:
            self.step_frame()  # one frame a tick: the executor serves the others in between
            return
        start = time.monotonic()
        while (due := self.pacer.next_frame_due()) is not None:
            going = self.step_frame()
            self.health.frame_late(self.pacer.lateness(due))
            if not going or time.monotonic() - start > MAX_TICK:
                return  # stopped, or catching up: let the executor serve the others

    def step_frame(self) -> bool:
        """Advance one frame and publish it; False when the twin stopped (unstable or done)."""
        try:
            self.twin.advance()
        except SimulationUnstable as exc:
            self.failed(exc)
            return False
        return self.stepped(framed=True)

    def failed(self, exc: SimulationUnstable) -> None:
        """The engine failed: say so, and close the recording; the twin waits for a reset."""
        self.get_logger().error(f"t = {self.twin.time:.6f} s: simulation unstable: {exc}; "
                                f"poses stop until ~/reset")
        self._publish_diagnostics("ERROR", f"simulation unstable: {exc}")
        self.close_recording()

    def publish_clock(self) -> None:
        """/clock at the twin's time."""
        now = self.twin.time_ns
        self.outputs.publish("clock", ma.clock_msg(now), now)

    def stepped(self, framed: bool) -> bool:
        """After the twin ran: publish the frame that ended (``framed``), measure and report;
        False when ``duration`` is reached (the recording closed, ``finished`` done)."""
        if framed:
            self.outputs.publish_frame(self.twin.frame())
        rtf = self.pacer.measured()
        if rtf is not None:
            self.health.measured_rtf = rtf
        if self.health.due(self.twin.time):
            self._routine_diagnostics()
        if 0 < self.duration <= self.twin.time + 0.5 * self.twin.sim.dt:
            self.get_logger().info(f"duration {self.duration:g} s reached")
            self.close_recording()
            self.finished.set_result(True)
            return False
        return True

    # ------------------------------------------------------------------ inputs
    def _reject(self, what: str, exc: Exception) -> None:
        text = self.health.rejected(what, exc)
        self.get_logger().warning(f"t = {self.twin.time:.6f} s: {text}")
        self._publish_diagnostics("WARN", text)

    def _on_command(self, name: str, msg: Float64, info: dict) -> None:
        self.health.pressure.received(TOPICS[name].name, info.get("publication_sequence_number"))
        ns = self.twin.time_ns
        self.outputs.record(name, msg, ns)  # every command received, as a bag would hold it
        try:
            drive = self.twin.command(name, msg.data)
        except CommandRejected as exc:
            self._reject(f"{name} command", exc)
            return
        self._show_drive()
        self.get_logger().info(f"t = {ns * 1e-9:.6f} s: {name} command {msg.data:g} applied; "
                               f"drive {drive.amplitude:g} m at {drive.frequency:g} Hz")

    def _show_drive(self) -> None:
        """Set the amplitude and frequency parameters to the drive in force (after a topic
        command), so that GetParameters and parameter events tell the truth."""
        drive = self.twin.sim.drive
        with self.gate.opened():
            self.set_parameters([Parameter("amplitude", value=float(drive.amplitude)),
                                 Parameter("frequency", value=float(drive.frequency))])

    def _on_parameters(self, params: list[Parameter]) -> SetParametersResult:
        """Apply run-time parameter updates (checked by ``gate.before``); a refusal changes
        nothing. A change of amplitude or frequency is recorded as a command on its shaker
        topic, so that the recording holds the whole drive schedule."""
        if self.gate.open:
            return SetParametersResult(successful=True)
        changes = {p.name: p.value for p in params}
        refused = self.gate.refusal(list(changes))
        if refused is not None:  # already counted; rclpy's range check is looser at the edges
            return SetParametersResult(successful=False, reason=refused)
        try:
            if "amplitude" in changes or "frequency" in changes:
                drive = self.twin.sim.drive
                self.twin.set_drive(changes.get("amplitude", drive.amplitude),
                                    changes.get("frequency", drive.frequency))
        except CommandRejected as exc:
            self._reject("parameter update", exc)
            return SetParametersResult(successful=False, reason=str(exc))
        for name in DRIVE_TOPICS:
            if name in changes:
                self.outputs.record(name, Float64(data=float(changes[name])), self.twin.time_ns)
        if "publish_rate" in changes:
            self.twin.set_publish_rate(changes["publish_rate"])
        if "drift_window" in changes:
            self.twin.set_drift_window(changes["drift_window"])
        if "duration" in changes:
            self.duration = float(changes["duration"])
        if "publish_rate" in changes or "real_time_factor" in changes:
            self.pacer.real_time_factor = float(changes.get("real_time_factor",
                                                            self.pacer.real_time_factor))
            self._timer.timer_period_ns = round(self.pacer.tick_period() * 1e9)
            self.pacer.restart()
        return SetParametersResult(successful=True)

    # ------------------------------------------------------------------ operations (services)
    def reset(self) -> str:
        """Start again from the scene's initial state with the current drive (the clock goes
        on); the message that says so. Lockstep requests still queued end there."""
        was = self.twin.unstable
        self.simulation.abandon(f"reset at t = {self.twin.time:.6f} s")
        self.twin.reset()
        self.pacer.restart()
        self.outputs.publish_markers(self.twin.sim.geometry, self.twin.time_ns)
        message = (f"reset at t = {self.twin.time:.6f} s" + (f" after: {was}" if was else "")
                   + ("; the recording was closed by the failure and stays closed"
                      if was and self.recorder is not None else ""))
        self.get_logger().info(message)
        self._publish_diagnostics("OK", message)
        return message

    def pause(self, paused: bool) -> str:
        """Pause (True) or resume (False) the simulation (``~/pause``: resuming plays an
        unstable twin too, which runs once reset; a stopped twin stays stopped when paused);
        the message that says so."""
        target = RunState.PAUSED if paused else RunState.PLAYING
        if not (self.run_state is target or paused and self.run_state is RunState.STOPPED):
            self._enter(target)
        word = self.run_state.value if paused else "running"  # paused, or stopped
        message = f"{word} at t = {self.twin.time:.6f} s"
        self.get_logger().info(message)
        self._routine_diagnostics()
        return message

    def set_run_state(self, target: RunState) -> str:
        """Play, pause, stop or quit (SetSimulationState); the message that says so.
        TransitionRefused (``run_state.check_transition``) changes nothing."""
        check_transition(self.run_state, target, unstable=self.twin.unstable)
        self._enter(target)
        message = f"{target.value} at t = {self.twin.time:.6f} s"
        self.get_logger().info(message)
        if target is not RunState.QUITTING:
            self._routine_diagnostics()
        return message

    def _enter(self, target: RunState) -> None:
        """Go to ``target``: playing, stopping (a reset) and quitting end the lockstep
        requests still queued; quitting closes the recording and finishes the node."""
        if target is not RunState.PAUSED:
            self.simulation.abandon(f"the simulation was set to {target.value}")
        if target is RunState.STOPPED:
            self.reset()
        self.run_state = target
        if target is RunState.PLAYING:
            self.pacer.restart()
        if target is RunState.QUITTING:
            self.close_recording()
            self.finished.set_result(True)


def main(args: list[str] | None = None) -> int:
    """Console script ``twin_node``: exit status 0 when ``duration`` is reached or on SIGINT
    or SIGTERM (recording closed), 2 when a parameter, the scene or the recording cannot
    start (one line on stderr), 3 (RECORDING_FAILED) when the run ended either way but its
    recording had stopped on a write error (the ERROR line said which and what is kept)."""
    return run("twin_node", lambda: TwinNode(background=True),
               until_finished=lambda node: True, args=args,
               refused=(SceneError, SimulationUnstable, OSError, MissingDependency),
               exit_status=lambda node: node.exit_status)


if __name__ == "__main__":
    sys.exit(main())
