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

Parameters: every float parameter also takes an integer (``-p duration:=5``), at start and at
run time. A value out of range at start ends the node with exit status 2 and one line naming
the parameter and its range; at run time it is refused with a warning, a WARN diagnostic and a
count in ``rejected_inputs`` (a pre-set callback sees it before rclpy's own range check, which
would refuse it silently). ``amplitude`` and ``frequency`` always show the drive in force, also
after a command on the shaker topics.

Run: ``twin_node --ros-args --params-file config/twin.yaml`` or ``sawtooth-twin node``.
"""
from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.task import Future
from std_msgs.msg import Float64
from std_srvs.srv import SetBool, Trigger

import msg_adapters as ma

from .. import __version__
from ..engine.scene import Scene
from ..errors import SceneError, SimulationUnstable
from ..resources import find_scene
from ..viz.url import checked_url
from .commands import COMMAND_RANGES, RATE_RANGE, WINDOW_RANGE, CommandRejected, checked_value
from .interface import DRIVE_TOPICS, FIXED_FRAME_ID, FRAME_ID, SERVICES, TOPICS
from .main import destroyed_on_error, run
from .recorder import McapRecorder
from .twin import Frame, Twin, with_drive

DIAGNOSTICS_PERIOD = 1.0  # [s of simulated time] between routine diagnostics
HEARTBEAT_PERIOD = 1.0  # [s wall] diagnostics at least this often while paused or stopped
MAX_TICK = 0.05  # [s wall] a tick stops stepping after this, so services stay responsive
# The pacing timer fires four times per frame period, so that a frame waits at most a quarter
# period once due: at one tick per period the ticks race the schedule (a tick a little early
# finds its frame not yet due, which then goes out a period late).
TICKS_PER_FRAME = 4


class ParameterRefused(SceneError):
    """A parameter value the node refuses; the message names the parameter and what is
    allowed."""


@dataclass(frozen=True)
class Param:
    """A declared parameter: default, description, range (float parameters), read-only
    (structural: set at start only)."""
    default: object
    description: str
    lo: float | None = None
    hi: float | None = None
    read_only: bool = False

    def descriptor(self, name: str) -> ParameterDescriptor:
        """The ParameterDescriptor of parameter ``name``: its description, and its range if it has
        one."""
        d = ParameterDescriptor(name=name, description=self.description,
                                read_only=self.read_only)
        if self.lo is not None:
            d.floating_point_range = [FloatingPointRange(from_value=self.lo, to_value=self.hi,
                                                         step=0.0)]
        return d

    def checked(self, name: str, value: object) -> object:
        """``value`` as this parameter holds it (an integer becomes a float for a float
        parameter); ParameterRefused naming the parameter and what is allowed."""
        if self.lo is not None:
            try:
                return checked_value(name, value, self.lo, self.hi)
            except CommandRejected as exc:
                raise ParameterRefused(f"parameter {exc}") from None
        kind = type(self.default)
        if type(value) is not kind:
            raise ParameterRefused(f"parameter {name} = {value!r} is not a {kind.__name__}: "
                                   f"{self.description}")
        if name in ("frame_id", "fixed_frame_id") and (not value or value.startswith("/")
                                                       or any(c.isspace() for c in value)):
            raise ParameterRefused(f"parameter {name} = {value!r}: allowed a non-empty name "
                                   "without spaces or a leading '/' (e.g. rig1/channel)")
        if name == "rerun" and value:
            try:
                checked_url(value, what="parameter rerun =")
            except ValueError as exc:
                raise ParameterRefused(f"{exc}; or empty: no stream") from None
        return value


PARAMETERS = {
    "scene": Param("standard", "scene file, or the name of one in config/scenes",
                   read_only=True),
    "publish_rate": Param(30.0, "frames per second of simulated time [Hz]", *RATE_RANGE),
    "real_time_factor": Param(1.0, "simulated seconds per wall second; 0: as fast as it can",
                              0.0, 100.0),
    "record": Param("", "MCAP file to record to; empty: no recording", read_only=True),
    "overwrite": Param(False, "replace an existing recording file", read_only=True),
    "duration": Param(0.0, "simulated seconds after which the node closes the recording and "
                      "exits with status 0; 0: unbounded", 0.0, 1.0e9),
    "amplitude": Param(0.0075, "drive amplitude [m] (initial; also settable at run time)",
                       *COMMAND_RANGES["amplitude"]),
    "frequency": Param(5.0, "drive frequency [Hz] (initial; also settable at run time)",
                       *COMMAND_RANGES["frequency"]),
    "drift_window": Param(5.0, "simulated seconds over which drift_speed is averaged [s]",
                          *WINDOW_RANGE),
    "frame_id": Param(FRAME_ID, "frame of the poses, clouds and markers (one per rig, e.g. "
                      "rig1/channel)", read_only=True),
    "fixed_frame_id": Param(FIXED_FRAME_ID, "parent of frame_id on /tf_static (identity "
                            "transform; e.g. world, or rig1/world)", read_only=True),
    "rerun": Param("", "rerun viewer to stream to live, e.g. rerun+http://127.0.0.1:9876/proxy; "
                   "empty: none", read_only=True),
    "rerun_velocities": Param(False, "velocity arrows in the live rerun stream",
                              read_only=True),
}


class TwinNode(Node):
    """The digital twin (see the module docstring). ``finished`` completes when ``duration``
    is reached; the caller then destroys the node (which closes the recording)."""

    def __init__(self, node_name: str = "sawtooth_twin", **kwargs) -> None:
        super().__init__(node_name, **kwargs)
        self.recorder = self.live = None  # what destroy_node closes
        with destroyed_on_error(self):  # e.g. a refused parameter, a signal while starting
            values = {name: self._declare(name, p) for name, p in PARAMETERS.items()}
            scene_path = find_scene(values["scene"])
            self._scene_text = scene_path.read_text()
            scene = with_drive(Scene.from_yaml_text(self._scene_text, source=str(scene_path)),
                               values["amplitude"], values["frequency"])
            self.twin = Twin(scene, publish_rate=values["publish_rate"],
                             drift_window=values["drift_window"])
            self.real_time_factor = values["real_time_factor"]
            self.duration = values["duration"]
            self.frame_id = values["frame_id"]
            if values["fixed_frame_id"] == self.frame_id:
                raise ParameterRefused(f"parameters fixed_frame_id and frame_id are both "
                                       f"{self.frame_id!r}: allowed two different frames")
            self.fixed_frame_id = values["fixed_frame_id"]
            self.finished = Future()
            self.paused = False
            self.rejections = 0
            self._last_problem = ""
            self._refused_now: dict[str, str] = {}  # parameter -> reason, in the set call under way
            self._showing_drive = False  # True while the node itself updates amplitude/frequency
            self._radius = scene.particles.radius
            n = scene.particles.count
            self._ids = list(range(n))
            self._tracers = self.twin.sim.tracers.copy()

            self.pubs = {key: self.create_publisher(t.type, t.name, t.qos)
                         for key, t in TOPICS.items() if not t.inbound}
            self.subs = {key: self.create_subscription(t.type, t.name,
                                                       lambda m, key=key: self._on_command(key, m),
                                                       t.qos)
                         for key, t in TOPICS.items() if t.inbound}
            # fully qualified names, resolved once (the recorder needs one per message)
            self.topic_names = {key: end.topic_name
                                for key, end in {**self.pubs, **self.subs}.items()}
            self.srv_reset = self.create_service(SERVICES["reset"].type, SERVICES["reset"].name,
                                                 self._on_reset)
            self.srv_pause = self.create_service(SERVICES["pause"].type, SERVICES["pause"].name,
                                                 self._on_pause)
            self.add_pre_set_parameters_callback(self._before_parameters)
            self.add_on_set_parameters_callback(self._on_parameters)

            self.live = self._open_live(values["rerun"], values["rerun_velocities"])
            self.recorder = self._open_recording(values["record"], values["overwrite"], scene_path)
            self._publish("tf_static", ma.static_transform(
                self.fixed_frame_id, self.frame_id, stamp_ns=self.twin.time_ns), self.twin.time_ns)
            self._publish_markers()
            self._repace()
            self._schedule_started = False  # restarted at the first tick
            self.measured_rtf: float | None = None  # [x real time], None until measured
            # pacing: how late frames are against their wall-clock schedule (paced runs only)
            self.late_frames = 0  # frames published more than one publish period late
            self._lateness_max = 0.0  # [publish periods], largest since the last diagnostics
            self._next_diagnostics = 0.0
            self._last_diagnostics_wall = -math.inf
            # Both timers run on the steady clock: the twin makes simulated time itself.
            steady = Clock(clock_type=ClockType.STEADY_TIME)
            self._timer = self.create_timer(self._tick_period(), self._tick, clock=steady)
            self._heartbeat = self.create_timer(HEARTBEAT_PERIOD, self._on_heartbeat,
                                                clock=steady)
            self.get_logger().info(
                f"twin of {scene_path} ({n} spheres, {scene.integrator.method} dt = "
                f"{scene.integrator.dt:g} s) at {self.twin.publish_rate:g} Hz, real-time "
                f"factor {self.real_time_factor:g}, frame {self.frame_id}, clock on "
                f"{self.topic_names['clock']}"
                + (f", recording to {self.recorder.path}" if self.recorder else "")
                + (f", streaming to rerun at {self.live.url}" if self.live else ""))

    def _declare(self, name: str, p: Param) -> object:
        """Declare one parameter and return its checked start value (ParameterRefused).

        It is declared first without a type, to see what was given: a typed declaration of a
        float parameter raises on the integer that ``-p duration:=5`` or a YAML ``5`` gives.
        Then it is declared again with its type, range and description, holding the checked
        value (the integer as a float)."""
        given = self.declare_parameter(
            name, p.default, ParameterDescriptor(dynamic_typing=True)).value
        self.undeclare_parameter(name)
        value = p.checked(name, given)
        self.declare_parameter(name, value, p.descriptor(name), ignore_override=True)
        return value

    # ------------------------------------------------------------------ outputs
    def _open_live(self, url: str, velocities: bool):
        """The live rerun stream to ``url`` (None when empty)."""
        if not url:
            return None
        # rerun loads only for a node that streams to it
        from ..viz.live import LiveStream
        return LiveStream(url, name=self.get_fully_qualified_name(), radius=self._radius,
                          velocities=velocities, scene_yaml=self._scene_text)

    def close_live(self) -> None:
        """Send what the live stream holds (waiting a little for the viewer) and close it."""
        if self.live is not None:
            live, self.live = self.live, None
            c = live.close()
            self.get_logger().info(f"rerun stream to {live.url} closed: {c.frames_sent} frames "
                                   f"sent, {c.frames_dropped} dropped")

    def _open_recording(self, record: str, overwrite: bool, scene_path: Path):
        if not record:
            return None
        meta = {"scene_yaml": self._scene_text, "scene_path": str(scene_path),
                "radius": repr(self._radius), "frame_id": self.frame_id, "version": __version__,
                "amplitude": repr(self.twin.sim.drive.amplitude),
                "frequency": repr(self.twin.sim.drive.frequency),
                "publish_rate": repr(self.twin.publish_rate), "namespace": self.get_namespace()}
        rec = McapRecorder(record, overwrite=overwrite, metadata={"sawtooth_twin": meta})
        for end in (*self.pubs.values(), *self.subs.values()):
            rec.add_topic(end.topic_name, end.msg_type, end.qos_profile)
        return rec

    def _record(self, key: str, msg, stamp_ns: int) -> None:
        """Message ``msg`` of topic ``key`` (TOPICS), published or received at ``stamp_ns``,
        to the recording and the live stream, if there are."""
        if self.recorder is not None and not self.recorder.closed:
            topic = self.topic_names[key]
            if isinstance(msg, bytes):
                self.recorder.write_serialized(topic, msg, log_time_ns=stamp_ns)
            else:
                self.recorder.write(topic, msg, log_time_ns=stamp_ns)
        if self.live is not None:
            self.live.offer(key, msg, stamp_ns)

    def _publish(self, key: str, msg, stamp_ns: int) -> None:
        self.pubs[key].publish(msg)
        self._record(key, msg, stamp_ns)

    def close_recording(self) -> None:
        """Close the MCAP recording, if one is open, and log where it is."""
        if self.recorder is not None and not self.recorder.closed:
            self.recorder.close()
            self.get_logger().info(f"recording closed: {self.recorder.path} "
                                   f"({self.recorder.message_count} messages)")

    def close(self) -> None:
        """Stop the timers, close the recording (logging it) and the live stream; the node
        stays alive (its last log lines can still reach /rosout). Closing twice does nothing
        more."""
        for timer in (getattr(self, "_timer", None), getattr(self, "_heartbeat", None)):
            if timer is not None:
                timer.cancel()
        self.close_recording()
        self.close_live()

    def destroy_node(self) -> None:
        """:meth:`close`, then destroy the node: in this order, so that nothing publishes into
        a context that is going away."""
        self.close()
        super().destroy_node()

    # ------------------------------------------------------------------ publishing
    def _publish_markers(self) -> None:
        geom = self.twin.sim.geometry
        if geom is None:
            return
        walls = list(geom.polylines)
        half = max(float(abs(p[:, 0]).max()) for p in walls)
        cells = [[(-half, k * geom.cell_length), (half, k * geom.cell_length)]
                 for k in range(geom.cells)]
        msg = ma.channel_markers(walls, cells, stamp_ns=self.twin.time_ns,
                                 frame_id=self.frame_id, z=0.0, line_width=0.001)
        self._publish("markers", msg, self.twin.time_ns)

    def _publish_frame(self, f: Frame) -> None:
        ns = f.stamp_ns
        self._publish("clock", ma.clock_msg(ns), ns)
        self._publish("poses", ma.pose_array_cdr(
            f.positions, f.rotation_vectors, stamp_ns=ns, frame_id=self.frame_id,
            z=self._radius), ns)
        self._publish("cloud", ma.particle_cloud(
            f.positions, f.velocities, self._ids, self._tracers, z=self._radius, stamp_ns=ns,
            frame_id=self.frame_id), ns)
        if math.isfinite(f.drift):
            self._publish("drift", Float64(data=f.drift), ns)
            self._publish("drift_stamped", ma.drift_twist(f.drift, stamp_ns=ns,
                                                          frame_id=self.frame_id), ns)

    def _publish_diagnostics(self, level: str, message: str) -> None:
        """One DiagnosticStatus named after this node (fully qualified, so each rig has its
        own), hardware id = the namespace; every value a finite number or a word."""
        sim = self.twin.sim
        drive = sim.drive
        values = {"simulated_time_s": self.twin.time,
                  "target_real_time_factor": self.real_time_factor,
                  "kinetic_energy_J": sim.kinetic_energy(), "spheres": sim.scene.particles.count,
                  "amplitude_m": drive.amplitude, "frequency_hz": drive.frequency,
                  "rejected_inputs": self.rejections, "last_rejection": self._last_problem,
                  "paused": str(self.paused), "resets": self.twin.resets,
                  "stability": self.twin.unstable or "ok"}
        if self.measured_rtf is not None:  # left out until a second of running measured it
            values["real_time_factor"] = self.measured_rtf
        if self.live is not None:
            c = self.live.counts()
            values.update(rerun_frames_sent=c.frames_sent, rerun_frames_dropped=c.frames_dropped,
                          rerun_messages_dropped=c.messages_dropped,
                          rerun_connected=str(c.connected), rerun_connections=c.connections)
        if self.real_time_factor > 0:
            values["frame_lateness_max_periods"] = self._lateness_max
            values["late_frames"] = self.late_frames
            self._lateness_max = 0.0
        ns = self.twin.time_ns
        msg = ma.diagnostic_array([ma.Status(name=self.get_fully_qualified_name(), level=level,
                                             message=message,
                                             hardware_id=self.get_namespace(),
                                             values=values)], stamp_ns=ns)
        self._last_diagnostics_wall = time.monotonic()
        self._publish("diagnostics", msg, ns)

    def _routine_diagnostics(self) -> None:
        """The node's status: ERROR while unstable, OK "paused", else every warning that holds
        (several clocks, behind real time, the rerun stream stopped or not taken), joined
        into one WARN so that none hides another, or OK "running"."""
        if self.twin.unstable is not None:
            self._publish_diagnostics("ERROR", f"simulation unstable: {self.twin.unstable}")
            return
        if self.paused:
            self._publish_diagnostics("OK", "paused")
            return
        warnings = []
        clock_topic = self.topic_names["clock"]
        clocks = self.count_publishers(clock_topic)
        if clocks > 1:
            warnings.append(f"{clocks} publishers on {clock_topic}: sim-time nodes see several "
                            "clocks; remap /clock per rig (-r /clock:=clock)")
        rtf = self.measured_rtf
        if self.real_time_factor > 0 and rtf is not None and rtf < 0.9 * self.real_time_factor:
            warnings.append(f"running at {rtf:.2f} x real time, below the "
                            f"{self.real_time_factor:g} asked")
        if self.live is not None:
            c = self.live.counts()
            if c.error is not None:
                warnings.append(f"rerun stream stopped: {c.error}")
            elif not c.connected:
                warnings.append(f"rerun viewer at {self.live.url} not taking frames "
                                f"({c.frames_dropped} dropped so far)")
        if warnings:
            self._publish_diagnostics("WARN", "; ".join(warnings))
        else:
            self._publish_diagnostics("OK", "running")

    def _on_heartbeat(self) -> None:
        """Diagnostics on wall time while the simulated clock stands (paused, unstable) or
        crawls, so that an aggregator does not mark the twin stale."""
        quiet = time.monotonic() - self._last_diagnostics_wall
        if ((self.paused or self.twin.unstable is not None) and quiet >= 0.5 * HEARTBEAT_PERIOD
                or quiet >= 2.0 * HEARTBEAT_PERIOD):
            self._routine_diagnostics()

    # ------------------------------------------------------------------ stepping
    def _tick_period(self) -> float:
        if self.real_time_factor <= 0:
            return 0.0
        return 1.0 / (TICKS_PER_FRAME * self.twin.publish_rate * self.real_time_factor)

    def _repace(self) -> None:
        """Start pacing (and measuring the pace) afresh from now, after a pause, a reset or a
        change of pace."""
        self._wall0 = time.monotonic()
        self._sim0 = self.twin.time
        self._rtf_mark = (self._wall0, self._sim0)

    def _tick(self) -> None:
        if self.paused or self.twin.unstable is not None or self.finished.done():
            return
        if not self._schedule_started:
            # the schedule starts when the executor runs, not when the node was built
            self._schedule_started = True
            self._repace()
        if self.real_time_factor <= 0:
            self.step_frame()  # one frame a tick: the executor serves the others in between
            return
        start = time.monotonic()
        while self.twin.next_frame_time <= \
                self._sim0 + self.real_time_factor * (time.monotonic() - self._wall0):
            due = self._wall0 + (self.twin.next_frame_time - self._sim0) / self.real_time_factor
            going = self.step_frame()
            late = (time.monotonic() - due) * self.twin.publish_rate * self.real_time_factor
            self._lateness_max = max(self._lateness_max, late)
            self.late_frames += late > 1.0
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
        self._publish_frame(frame)
        now = time.monotonic()
        if now - self._rtf_mark[0] >= 1.0:
            self.measured_rtf = (self.twin.time - self._rtf_mark[1]) / (now - self._rtf_mark[0])
            self._rtf_mark = (now, self.twin.time)
        if self.twin.time >= self._next_diagnostics:
            self._next_diagnostics = self.twin.time + DIAGNOSTICS_PERIOD
            self._routine_diagnostics()
        if 0 < self.duration <= self.twin.time + 0.5 * self.twin.sim.dt:
            self.get_logger().info(f"duration {self.duration:g} s reached")
            self.close_recording()
            self.finished.set_result(True)
            return False
        return True

    # ------------------------------------------------------------------ inputs
    def _reject(self, what: str, exc: Exception) -> None:
        self.rejections += 1
        self._last_problem = f"{what}: {exc}"
        self.get_logger().warning(f"t = {self.twin.time:.6f} s: rejected {what}: {exc}")
        self._publish_diagnostics("WARN", f"rejected {what}: {exc}")

    def _on_command(self, name: str, msg: Float64) -> None:
        ns = self.twin.time_ns
        self._record(name, msg, ns)  # every command received, as a bag would hold it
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
        self._showing_drive = True
        try:
            self.set_parameters([Parameter("amplitude", value=float(drive.amplitude)),
                                 Parameter("frequency", value=float(drive.frequency))])
        finally:
            self._showing_drive = False

    def _before_parameters(self, params: list[Parameter]) -> list[Parameter]:
        """Pre-set callback: rclpy calls it before its own type and range checks, which would
        refuse a bad value without a word. Here an integer becomes a float for a float
        parameter, and every value the node refuses (wrong type, NaN, out of range, read
        only) is logged, counted and reported in a WARN diagnostic; rclpy then refuses it."""
        self._refused_now = {}
        out = []
        for param in params:
            p = PARAMETERS.get(param.name)  # None: rclpy's own, e.g. use_sim_time
            if p is None or self._showing_drive:
                out.append(param)
                continue
            if p.lo is not None and param.type_ == Parameter.Type.INTEGER:
                param = Parameter(param.name, Parameter.Type.DOUBLE, float(param.value))
            try:
                if p.read_only:
                    raise ParameterRefused(f"parameter {param.name} is read only (set it at "
                                           "start: --ros-args -p NAME:=VALUE)")
                p.checked(param.name, param.value)
            except ParameterRefused as exc:
                self._refused_now[param.name] = str(exc)
                self._reject("parameter update", exc)
            out.append(param)
        return out

    def _on_parameters(self, params: list[Parameter]) -> SetParametersResult:
        """Apply run-time parameter updates (checked by :meth:`_before_parameters`); a refusal
        changes nothing. A change of amplitude or frequency is recorded as a command on its
        shaker topic, so that the recording holds the whole drive schedule."""
        if self._showing_drive:
            return SetParametersResult(successful=True)
        changes = {p.name: p.value for p in params}
        refused = [self._refused_now[n] for n in changes if n in self._refused_now]
        if refused:  # already counted; rclpy's range check is looser at the edges
            return SetParametersResult(successful=False, reason=refused[0])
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
                self._record(name, Float64(data=float(changes[name])), self.twin.time_ns)
        if "publish_rate" in changes:
            self.twin.set_publish_rate(changes["publish_rate"])
        if "drift_window" in changes:
            self.twin.set_drift_window(changes["drift_window"])
        if "duration" in changes:
            self.duration = float(changes["duration"])
        if "publish_rate" in changes or "real_time_factor" in changes:
            self.real_time_factor = float(changes.get("real_time_factor",
                                                      self.real_time_factor))
            self._timer.timer_period_ns = round(self._tick_period() * 1e9)
            self._repace()
        return SetParametersResult(successful=True)

    def _on_reset(self, request: Trigger.Request, response: Trigger.Response):
        was = self.twin.unstable
        self.twin.reset()
        self._repace()
        self._publish_markers()
        response.success = True
        response.message = (f"reset at t = {self.twin.time:.6f} s"
                            + (f" after: {was}" if was else "")
                            + ("; the recording was closed by the failure and stays closed"
                               if was and self.recorder is not None else ""))
        self.get_logger().info(response.message)
        self._publish_diagnostics("OK", response.message)
        return response

    def _on_pause(self, request: SetBool.Request, response: SetBool.Response):
        self.paused = bool(request.data)
        if not self.paused:
            self._repace()
        response.success = True
        response.message = f"{'paused' if self.paused else 'running'} at t = {self.twin.time:.6f} s"
        self.get_logger().info(response.message)
        self._routine_diagnostics()
        return response


def main(args: list[str] | None = None) -> int:
    """Console script ``twin_node``: exit status 0 when ``duration`` is reached or on SIGINT
    or SIGTERM (recording closed), 2 when a parameter, the scene or the recording cannot
    start (one line on stderr)."""
    return run("twin_node", TwinNode, until_finished=lambda node: True, args=args,
               refused=(SceneError, SimulationUnstable, FileExistsError, FileNotFoundError))


if __name__ == "__main__":
    sys.exit(main())
