# SPDX-License-Identifier: MIT
"""The twin's ROS interface, one table: every topic with its message type, QoS profile, frame
and unit, and the services. The node, the commander, the recorder's readers (verify, the
demo) and the replay all take names and types from here.

QoS per topic: poses and clouds use ROS's sensor-data profile (best effort, keep last 5): a
late frame is worth less than the next. Commands are reliable, so none is lost. The channel
markers are reliable and transient local: they are published once, and a viewer that starts
later still gets them. Names are relative (a namespace applies) except ``/clock``, ``/diagnostics`` and
``/tf_static``, which rclpy's time source, the diagnostic aggregators and tf2 expect there
(several rigs remap ``/clock`` into their namespace; on ``/tf_static`` each rig adds its own
frames). Adding a topic is one entry here plus the
code that publishes or reads it. Every publisher's reliability, durability, history and depth
can be overridden at start (rclpy's QoS overrides, ``qos_overrides.<topic>.publisher.<policy>``).

The services are the twin's own two (private: ``~/reset``, ``~/pause``) and those of the ROS 2
simulation standard (simulation_interfaces, served by ``simulation_services.py``), with its
action. The standard leaves their names to the simulator; these are the names its
implementations give them (Gazebo's ros_gz_sim, O3DE): the interface's name in snake case,
relative, so that they are the rig's in a namespace (``/rig1/step_simulation``) and a tool
written for another simulator's defaults finds them in the root namespace.
"""
from __future__ import annotations

from dataclasses import dataclass

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray, TwistStamped
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    QoSProfile,
    ReliabilityPolicy,
    qos_profile_sensor_data,
)
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2
from simulation_interfaces.action import SimulateSteps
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

STREAM = qos_profile_sensor_data
COMMAND = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                     history=HistoryPolicy.KEEP_LAST)
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL, history=HistoryPolicy.KEEP_LAST)
# /clock: reliable keep-last-1 serves both reliable and best-effort (rclpy's time source) readers
CLOCK = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                   history=HistoryPolicy.KEEP_LAST)
STATUS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                    history=HistoryPolicy.KEEP_LAST)

FRAME_ID = "channel"  # the default frame of the poses, clouds and markers (parameter frame_id)
FIXED_FRAME_ID = "world"  # the default parent of FRAME_ID on /tf_static (fixed_frame_id)


def type_name(msg_type: type) -> str:
    """``pkg/msg/Type`` of an rclpy message class (e.g. geometry_msgs.msg.PoseArray)."""
    parts = getattr(msg_type, "__module__", "").split(".")
    if (not isinstance(msg_type, type) or len(parts) < 3 or parts[1] != "msg"
            or not hasattr(msg_type, "get_fields_and_field_types")):
        raise TypeError(f"expected an rclpy message class such as geometry_msgs.msg.PoseArray, "
                        f"got {msg_type!r}")
    return f"{parts[0]}/msg/{msg_type.__name__}"


@dataclass(frozen=True)
class Topic:
    """One topic of the twin: ``name`` (relative unless it starts with '/'), message ``type``,
    ``qos``; ``inbound``: the twin subscribes (else it publishes); ``framed``: its header's
    frame is the node's ``frame_id``; ``unit`` of its data, and what it carries."""

    name: str
    type: type
    qos: QoSProfile
    inbound: bool
    framed: bool
    unit: str
    carries: str

    @property
    def type_name(self) -> str:
        """``pkg/msg/Type``, as an MCAP schema names it."""
        return type_name(self.type)

    def under(self, namespace: str) -> str:
        """The fully qualified name in ``namespace`` ('' or '/rig1'; absolute names stay)."""
        return self.name if self.name.startswith("/") else f"{namespace}/{self.name}"


TOPICS: dict[str, Topic] = {
    "amplitude": Topic("shaker/amplitude", Float64, COMMAND, True, False, "m",
                       "the drive's amplitude command"),
    "frequency": Topic("shaker/frequency", Float64, COMMAND, True, False, "Hz",
                       "the drive's frequency command"),
    "poses": Topic("particles", PoseArray, STREAM, False, True, "m",
                   "sphere positions, z = R, orientation = the integrated spin"),
    "cloud": Topic("particles/cloud", PointCloud2, STREAM, False, True, "m, m/s",
                   "x, y, z, vx, vy (float32), id (uint32), tracer (uint8)"),
    "drift": Topic("drift_speed", Float64, STATUS, False, False, "m/s",
                   "mean v_y over drift_window"),
    "drift_stamped": Topic("drift_speed/stamped", TwistStamped, STATUS, False, True, "m/s",
                           "the drift speed as twist.linear.y, stamped (plots on sim time)"),
    "markers": Topic("channel/markers", MarkerArray, LATCHED, False, True, "m",
                     "walls (line strips), cell boundaries"),
    "tf_static": Topic("/tf_static", TFMessage, LATCHED, False, False, "m",
                       "fixed_frame_id -> frame_id, identity (tf2's static broadcaster QoS)"),
    "clock": Topic("/clock", Clock, CLOCK, False, False, "ns", "simulated time"),
    "diagnostics": Topic("/diagnostics", DiagnosticArray, STATUS, False, False, "",
                         "one status named after the node"),
}
DRIVE_TOPICS = ("amplitude", "frequency")  # the commands, by the name of what they set


@dataclass(frozen=True)
class Service:
    """One service (or action) of the twin node: ``name`` (private ``~/``, or relative: in the
    node's namespace), ``type``, what it does."""

    name: str
    type: type
    does: str


SERVICES: dict[str, Service] = {
    "reset": Service("~/reset", Trigger, "the scene's initial state with the current drive"),
    "pause": Service("~/pause", SetBool, "pause (true) or resume (false) the simulation"),
    "features": Service("get_simulator_features", GetSimulatorFeatures,
                        "the standard's features the twin supports, and its step size"),
    "get_state": Service("get_simulation_state", GetSimulationState,
                         "playing, paused or stopped"),
    "set_state": Service("set_simulation_state", SetSimulationState,
                         "play, pause, stop (pause and reset) or quit (close and exit 0)"),
    "reset_simulation": Service("reset_simulation", ResetSimulation,
                                "SCOPE_STATE: as ~/reset; the other scopes are refused"),
    "step": Service("step_simulation", StepSimulation,
                    "N steps while paused, answered when done"),
}
ACTIONS: dict[str, Service] = {
    "simulate_steps": Service("simulate_steps", SimulateSteps,
                              "N steps while paused, with feedback; a cancel stops it"),
}
