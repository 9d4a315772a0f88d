"""sawtooth_twin: a digital twin of a horizontally shaken granular ratchet.

Public API: :class:`Scene`, :class:`Simulator`, :class:`SceneError`, :class:`SimulationUnstable`.
"""
from .errors import SceneError, SimulationUnstable
from .engine.scene import Scene
from .engine.simulator import Simulator

__all__ = ["Scene", "Simulator", "SceneError", "SimulationUnstable"]
__version__ = "0.1.0"
