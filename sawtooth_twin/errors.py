# SPDX-License-Identifier: MIT
"""The two exceptions of the public API."""


class SceneError(ValueError):
    """A scene (or a command) asks for something the engine cannot do.

    The message names the offending key and the allowed range.
    """


class SimulationUnstable(RuntimeError):
    """The integration cannot be trusted: refused up front, or caught during a run.

    Attributes (``None`` where not applicable):
        time: simulated time of the failure [s].
        particle: index of the offending particle.
        max_dt: the largest time step that would resolve the stiffest contact [s].
    """

    def __init__(self, message: str, *, time: float | None = None,
                 particle: int | None = None, max_dt: float | None = None) -> None:
        super().__init__(message)
        self.time = time
        self.particle = particle
        self.max_dt = max_dt
