# SPDX-License-Identifier: MIT
"""Health reports <-> diagnostic_msgs/DiagnosticArray."""
from __future__ import annotations

import numbers
from dataclasses import dataclass, field

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from .stamps import header_msg

# DiagnosticStatus.level is a ROS `byte`: a 1-byte bytes object in Python.
LEVELS: dict[str, bytes] = {
    "OK": DiagnosticStatus.OK,
    "WARN": DiagnosticStatus.WARN,
    "ERROR": DiagnosticStatus.ERROR,
    "STALE": DiagnosticStatus.STALE,
}
_NAMES = {code: name for name, code in LEVELS.items()}


@dataclass(frozen=True)
class Status:
    """One diagnostic status.

    level: one of "OK", "WARN", "ERROR", "STALE"; values: key -> str, int or float (sent as
    text: str() of the value, which for a float is the shortest repr that reads back exactly).
    """
    name: str
    level: str
    message: str
    hardware_id: str = ""
    values: dict[str, str | float | int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.level not in LEVELS:
            raise ValueError(f"level must be one of {', '.join(LEVELS)}, got {self.level!r}")
        for attr in ("name", "message", "hardware_id"):
            if not isinstance(getattr(self, attr), str):
                raise TypeError(f"Status.{attr} must be a string, got "
                                f"{getattr(self, attr)!r}")
        for key, value in self.values.items():
            if not isinstance(key, str):
                raise TypeError(f"Status.values keys must be strings, got {key!r}")
            if not isinstance(value, (str, numbers.Real)) or isinstance(value, bool):
                raise TypeError(f"Status.values[{key!r}] must be a str, int or float, got "
                                f"{value!r}")
        object.__setattr__(self, "values", dict(self.values))  # the caller's dict may change


def diagnostic_array(statuses: list[Status], *, stamp_ns: int) -> DiagnosticArray:
    """DiagnosticArray stamped at ``stamp_ns`` [ns] (empty frame id) holding ``statuses``."""
    out = []
    for s in statuses:
        if not isinstance(s, Status):
            raise TypeError(f"statuses must hold Status objects, got {s!r}")
        out.append(DiagnosticStatus(
            level=LEVELS[s.level], name=s.name, message=s.message, hardware_id=s.hardware_id,
            values=[KeyValue(key=k, value=v if isinstance(v, str) else str(v))
                    for k, v in s.values.items()]))
    return DiagnosticArray(header=header_msg(stamp_ns, ""), status=out)


def diagnostic_statuses(msg: DiagnosticArray) -> list[Status]:
    """The statuses of a DiagnosticArray. Values come back as strings (the message carries
    text only); an unknown level byte raises ValueError."""
    out = []
    for s in msg.status:
        level = bytes(s.level) if not isinstance(s.level, int) else bytes([s.level])
        if level not in _NAMES:
            raise ValueError(f"status {s.name!r} has level {level!r}; known: "
                             + ", ".join(f"{v!r} ({k})" for k, v in LEVELS.items()))
        out.append(Status(name=s.name, level=_NAMES[level], message=s.message,
                          hardware_id=s.hardware_id,
                          values={kv.key: kv.value for kv in s.values}))
    return out

