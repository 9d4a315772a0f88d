# SPDX-License-Identifier: MIT
"""The twin node's parameters: the table ``PARAMETERS`` (default, description, range, read only),
their declaration, and the check of run-time updates before rclpy's own.

Every float parameter also takes an integer (``-p duration:=5``), at start and at run time. A
value out of range at start is a :class:`ParameterRefused` (the node ends with exit status 2 and
one line naming the parameter and its range); at run time :class:`ParameterGate` refuses it with
a warning, a WARN diagnostic and a count in ``rejected_inputs`` (the pre-set callback sees it
before rclpy's own range check, which would refuse it silently). Adding a parameter is one entry
in ``PARAMETERS`` plus the code in the node that applies it.
"""
from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass
from typing import Callable, Iterator

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor
from rclpy.node import Node
from rclpy.parameter import Parameter

from ..errors import SceneError
from ..viz.url import checked_url
from .commands import COMMAND_RANGES, RATE_RANGE, WINDOW_RANGE, CommandRejected, checked_value
from .interface import FIXED_FRAME_ID, FRAME_ID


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
    "start_paused": Param(False, "start paused: built, markers, /tf_static and one /clock "
                          "published, waiting for a play or a step", read_only=True),
}


def declare_parameters(node: Node) -> dict[str, object]:
    """Declare every parameter of PARAMETERS on ``node``, in the table's order, and return
    their checked start values (ParameterRefused for the first refused one).

    Each is declared first without a type, to see what was given: a typed declaration of a
    float parameter raises on the integer that ``-p duration:=5`` or a YAML ``5`` gives. Then it
    is declared again with its type, range and description, holding the checked value (the
    integer as a float)."""
    values = {}
    for name, p in PARAMETERS.items():
        given = node.declare_parameter(
            name, p.default, ParameterDescriptor(dynamic_typing=True)).value
        node.undeclare_parameter(name)
        values[name] = p.checked(name, given)
        node.declare_parameter(name, values[name], p.descriptor(name), ignore_override=True)
    return values


class ParameterGate:
    """The node's pre-set parameter callback (:meth:`before`) and what it found.

    rclpy calls it before its own type and range checks, which would refuse a bad value
    without a word. Here an integer becomes a float for a float parameter, and every value the
    node refuses (wrong type, NaN, out of range, read only) goes to ``reject`` (which logs,
    counts and reports it) and into ``refused``; rclpy then refuses it, and the on-set callback
    asks :meth:`refusal` so as to change nothing."""

    def __init__(self, reject: Callable[[str, Exception], None]) -> None:
        self._reject = reject
        self.refused: dict[str, str] = {}  # parameter -> reason, in the set call under way
        self.open = False  # True while the node itself updates amplitude/frequency

    @contextmanager
    def opened(self) -> Iterator[None]:
        """Let the node's own updates through unchecked (it shows the drive in force)."""
        self.open = True
        try:
            yield
        finally:
            self.open = False

    def before(self, params: list[Parameter]) -> list[Parameter]:
        """The pre-set callback: the parameters as rclpy is to set them."""
        self.refused = {}
        out = []
        for param in params:
            p = PARAMETERS.get(param.name)  # None: rclpy's own, e.g. use_sim_time
            if p is None or self.open:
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
                self.refused[param.name] = str(exc)
                self._reject("parameter update", exc)
            out.append(param)
        return out

    def refusal(self, names: list[str]) -> str | None:
        """The reason :meth:`before` refused the first of ``names`` it refused, or None."""
        refused = [self.refused[n] for n in names if n in self.refused]
        return refused[0] if refused else None
