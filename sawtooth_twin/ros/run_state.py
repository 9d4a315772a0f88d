# SPDX-License-Identifier: MIT
"""Whether the twin runs: playing, paused, stopped or quitting (the states of the ROS simulation
standard, simulation_interfaces' SimulationState), and which changes between them it allows.
No ROS here: ``simulation_services.py`` maps these states and refusals onto the standard's
messages and result codes.

- playing: frames are stepped and published at ``real_time_factor``;
- paused: nothing runs but what a lockstep request asks (StepSimulation, SimulateSteps);
- stopped: paused, with the scene's initial state restored on entering it (a reset: the clock
  goes on, stamps never go back); playing it starts from there;
- quitting: the node closes its recording and exits with status 0.

Refused (the standard's SetSimulationState codes): asking for the state the twin is in
(ALREADY_IN_TARGET_STATE); pausing a stopped twin (INCORRECT_TRANSITION, the example
SetSimulationState.srv gives; pause a playing twin and reset it instead, which leaves it
paused); playing a twin whose engine failed until it is reset (STATE_TRANSITION_ERROR).
"""
from __future__ import annotations

from enum import Enum


class RunState(Enum):
    """Whether the twin runs (see the module docstring)."""

    PLAYING = "playing"
    PAUSED = "paused"
    STOPPED = "stopped"
    QUITTING = "quitting"


class TransitionRefused(Exception):
    """A change of RunState the twin refuses; the message says why and what to do instead."""


class AlreadyInState(TransitionRefused):
    """The twin is in the state asked for already."""


class IncorrectTransition(TransitionRefused):
    """No transition leads from the twin's state to the one asked for."""


class TransitionFailed(TransitionRefused):
    """The transition exists, but the twin cannot make it now."""


def check_transition(current: RunState, target: RunState, *, unstable: str | None) -> None:
    """Raise the TransitionRefused that a change from ``current`` to ``target`` meets, if any;
    ``unstable``: the engine's failure while the twin waits for a reset, or None."""
    if target is current:
        raise AlreadyInState(f"the simulation is {current.value} already")
    if current is RunState.STOPPED and target is RunState.PAUSED:
        raise IncorrectTransition(
            "a stopped simulation cannot be paused (SetSimulationState: pausing when stopped "
            "is an incorrect transition); play it, or pause the playing simulation and reset "
            "it (ResetSimulation, SCOPE_STATE), which leaves it paused at the initial state")
    if target is RunState.PLAYING and unstable is not None:
        raise TransitionFailed(f"the simulation cannot play: it became unstable ({unstable}); "
                               f"reset it first (ResetSimulation, SCOPE_STATE, or ~/reset)")
