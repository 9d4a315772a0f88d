# SPDX-License-Identifier: MIT
"""sawtooth_twin: a digital twin of a horizontally shaken granular ratchet.

Public API: :class:`Scene`, :class:`Simulator`, :class:`SceneError`, :class:`SimulationUnstable`.
The layers are folders (README, "Layout"): ``engine/`` (the physics, no ROS), ``ros/`` (the
nodes), ``recording/`` (reading MCAP files), ``viz/`` (rerun), ``studies/`` (sweeps and
reports), ``cli/`` (``sawtooth-twin``); ``errors.py``, ``checks.py`` and ``resources.py`` serve
them all.
"""
from .errors import SceneError, SimulationUnstable

__all__ = ["Scene", "Simulator", "SceneError", "SimulationUnstable"]
__version__ = "0.1.0"


def __getattr__(name: str) -> object:
    """``Scene`` and ``Simulator``, imported on first use: a program that needs no engine
    (``shaker_commander``, the replay) does not load numba by importing this package."""
    if name == "Scene":
        from .engine.scene import Scene  # the engine: numba and scipy, loaded on first use
        return Scene
    if name == "Simulator":
        from .engine.simulator import Simulator  # the engine, loaded on first use
        return Simulator
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
