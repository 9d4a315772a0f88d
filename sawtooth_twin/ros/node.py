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
from rclpy.task import Future
from std_msgs.msg import Float64

import msg_adapters as ma

from .. import __version__
from ..engine.scene import Scene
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
from .services import create_services, set_bool, trigger
from .twin import Twin, with_drive


class TwinNode(Node):
    """The digital twin (see the module docstring). ``finished`` completes when ``duration``
    is reached; the caller then destroys the node (which closes the recording)."""

    def __init__(self, node_name: str = "sawtooth_twin", **kwargs) -> None:
        super().__init__(node_name, **kwargs)
        self.outputs: Outputs | None = None  # what destroy_node closes
        with destroyed_on_error(self):  # e.g. a refused parameter, a signal while starting
            values = declare_parameters(self)
            scene_path = find_scene(values["scene"])
            scene_text = scene_path.read_text()
            scene = with_drive(Scene.from_yaml_text(scene_text, source=str(scene_path)),
                               values["amplitude"], values["frequency"])
            self.twin = Twin(scene, publish_rate=values["publish_rate"],
                             drift_window=values["drift_window"])
            self.pacer = Pacer(self.twin, values["real_time_factor"])
            self.duration = values["duration"]
            self.frame_id = values["frame_id"]
            if values["fixed_frame_id"] == self.frame_id:
                raise ParameterRefused(f"parameters fixed_frame_id and frame_id are both "
                                       f"{self.frame_id!r}: allowed two different frames")
            self.fixed_frame_id = values["fixed_frame_id"]
            self.finished = Future()
            self.paused = False
            self.health = Health()
            self.gate = ParameterGate(self._reject)

            self.outputs = Outputs(self, self._on_command, frame_id=self.frame_id,
                                   radius=scene.particles.radius,
                                   tracers=self.twin.sim.tracers.copy(),
                                   on_recording_failed=self._on_recording_failed)
            create_services(self, {"reset": trigger(self.reset), "pause": set_bool(self.pause)})
            self.add_pre_set_parameters_callback(self.gate.before)
            self.add_on_set_parameters_callback(self._on_parameters)

            if values["rerun"]:
                self.outputs.open_live(values["rerun"], name=self.get_fully_qualified_name(),
                                       velocities=values["rerun_velocities"],
                                       scene_yaml=scene_text)
            if values["record"]:
                self.outputs.open_recording(values["record"], overwrite=values["overwrite"],
                                            metadata=self._recording_metadata(scene_text,
                                                                              scene_path))
            now = self.twin.time_ns
            self.outputs.publish_static_transform(self.fixed_frame_id, now)
            self.outputs.publish_markers(self.twin.sim.geometry, now)
            # Both timers run on the steady clock: the twin makes simulated time itself.
            steady = Clock(clock_type=ClockType.STEADY_TIME)
            self._timer = self.create_timer(self.pacer.tick_period(), self._tick, clock=steady)
            self._heartbeat = self.create_timer(HEARTBEAT_PERIOD, self._on_heartbeat,
                                                clock=steady)
            self.get_logger().info(
                f"twin of {scene_path} ({scene.particles.count} spheres, "
                f"{scene.integrator.method} dt = {scene.integrator.dt:g} s) at "
                f"{self.twin.publish_rate:g} Hz, real-time factor "
                f"{self.pacer.real_time_factor:g}, frame {self.frame_id}, clock on "
                f"{self.outputs.topic_names['clock']}"
                + (f", recording to {self.recorder.path}" if self.recorder else "")
                + (f", streaming to rerun at {self.live.url}" if self.live else ""))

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
            clocks=lambda: self.count_publishers(clock_topic)))

    def _on_recording_failed(self, failure) -> None:
        """The recording stopped (the ERROR line is logged): ERROR diagnostics from now on."""
        self.health.recording_stopped = failure.reason
        self._publish_diagnostics("ERROR", f"t = {self.twin.time:.6f} s: the twin runs on")

    def _on_heartbeat(self) -> None:
        if self.health.heartbeat_due(self.paused or self.twin.unstable is not None):
            self._routine_diagnostics()

    # ------------------------------------------------------------------ stepping
    def _tick(self) -> None:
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
            frame = self.twin.advance_frame()
        except SimulationUnstable as exc:
            self.get_logger().error(f"t = {self.twin.time:.6f} s: simulation unstable: {exc}; "
                                    f"poses stop until ~/reset")
            self._publish_diagnostics("ERROR", f"simulation unstable: {exc}")
            self.close_recording()
            return False
        self.outputs.publish_frame(frame)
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
        on); the message that says so."""
        was = self.twin.unstable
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
        """Pause (True) or resume (False) the simulation; the message that says so."""
        self.paused = paused
        if not paused:
            self.pacer.restart()
        message = f"{'paused' if paused else 'running'} at t = {self.twin.time:.6f} s"
        self.get_logger().info(message)
        self._routine_diagnostics()
        return message


def main(args: list[str] | None = None) -> int:
    """Console script ``twin_node``: exit status 0 when ``duration`` is reached or on SIGINT
    or SIGTERM (recording closed), 2 when a parameter, the scene or the recording cannot
    start (one line on stderr), 3 (RECORDING_FAILED) when the run ended either way but its
    recording had stopped on a write error (the ERROR line said which and what is kept)."""
    return run("twin_node", TwinNode, until_finished=lambda node: True, args=args,
               refused=(SceneError, SimulationUnstable, OSError),
               exit_status=lambda node: node.exit_status)


if __name__ == "__main__":
    sys.exit(main())
