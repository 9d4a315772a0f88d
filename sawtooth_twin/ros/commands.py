# SPDX-License-Identifier: MIT
"""What the twin accepts as a command or setting, and the check of it: the drive's ranges (the
engine's ``bounds.DRIVE_BOUNDS``, as scenes and the node's parameter ranges have them; within
them the engine's own check, can dt resolve the impacts, has the last word), the publish rate
and the drift window. No rclpy here, and of the engine only its table of bounds, so the shaker
commander checks its profiles with it and starts without numba."""
from __future__ import annotations

from ..checks import number_in
from ..engine.bounds import DRIVE_BOUNDS
from ..errors import SceneError

COMMAND_RANGES = {name: (b.lo, b.hi) for name, b in DRIVE_BOUNDS.items()}  # [m], [Hz]
RATE_RANGE = (0.1, 1000.0)  # publish_rate [Hz of simulated time]
WINDOW_RANGE = (0.01, 1000.0)  # drift_window [s]


class CommandRejected(SceneError):
    """A drive command or parameter value that the twin refuses (the drive stays as it was)."""


def checked_value(name: str, value: object, lo: float, hi: float) -> float:
    """``value`` as a float if it is a finite number in [lo, hi]; else CommandRejected naming
    ``name`` and the allowed range."""
    return number_in(name, value, lo, hi, error=CommandRejected)
