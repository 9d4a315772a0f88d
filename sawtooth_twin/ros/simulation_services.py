# SPDX-License-Identifier: MIT
"""The ROS 2 simulation standard on the twin node: simulation_interfaces' services and its
SimulateSteps action (vendored in vendor/simulation_interfaces, names in ``interface.SERVICES``
and ``interface.ACTIONS``), mapped onto the node's operations; no physics here.

- GetSimulatorFeatures: ``FEATURES``, exactly what works, and in ``custom_info`` the step size.
- Get/SetSimulationState: the node's ``run_state.RunState``; a refused change answers with the
  standard's code (``REFUSED``).
- ResetSimulation: SCOPE_STATE only, as ``~/reset`` (the clock goes on: stamps never go back);
  any other scope, SCOPE_DEFAULT and SCOPE_ALL included, is RESULT_FEATURE_UNSUPPORTED.
- StepSimulation and SimulateSteps: a lockstep request (``twin.Lockstep``) while paused, queued
  and run by the node's stepping timer (:meth:`SimulationStandard.run`) slice by slice, so that
  the node serves other callbacks in between; the frames that fall due are published as in a
  free run, and at the end /clock shows where the twin stands. StepSimulation answers when
  done; SimulateSteps sends feedback after every slice and stops between two slices when
  cancelled. Not paused (playing, stopped) or unstable: RESULT_OPERATION_FAILED, as both
  definitions say. Playing, stopping, resetting or quitting ends the requests still queued
  (RESULT_OPERATION_FAILED, saying how far they got).
"""
from __future__ import annotations

import time
from collections import deque
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

from rclpy.action import ActionServer, CancelResponse
from rclpy.action.server import ServerGoalHandle
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.task import Future
from simulation_interfaces.action import SimulateSteps
from simulation_interfaces.msg import Result, SimulationState, SimulatorFeatures
from simulation_interfaces.srv import ResetSimulation, SetSimulationState

from .. import __version__
from ..errors import SimulationUnstable
from .interface import ACTIONS
from .run_state import (
    AlreadyInState,
    IncorrectTransition,
    RunState,
    TransitionFailed,
    TransitionRefused,
)
from .twin import Lockstep

if TYPE_CHECKING:
    from .node import TwinNode

F = SimulatorFeatures
# What the twin supports of the standard: each one is exercised by
# tests/ros/test_simulation_services.py. Not here: spawning, entities, named poses, worlds
# (one scene, nothing to spawn), resetting the time or the spawned entities.
FEATURES: dict[int, str] = {
    F.SIMULATION_RESET: "ResetSimulation",
    F.SIMULATION_RESET_STATE: "ResetSimulation SCOPE_STATE: the initial state, the drive in force",
    F.SIMULATION_STATE_GETTING: "GetSimulationState: playing, paused or stopped",
    F.SIMULATION_STATE_SETTING: "SetSimulationState: playing, stopped or quitting",
    F.SIMULATION_STATE_PAUSE: "SetSimulationState: paused",
    F.STEP_SIMULATION_SINGLE: "StepSimulation, steps = 1",
    F.STEP_SIMULATION_MULTIPLE: "StepSimulation, steps > 1",
    F.STEP_SIMULATION_ACTION: "SimulateSteps",
}
STATES = {SimulationState.STATE_PLAYING: RunState.PLAYING,
          SimulationState.STATE_PAUSED: RunState.PAUSED,
          SimulationState.STATE_STOPPED: RunState.STOPPED,
          SimulationState.STATE_QUITTING: RunState.QUITTING}
STATE_OF = {run: code for code, run in STATES.items()}
R = SetSimulationState.Response
REFUSED = {AlreadyInState: R.ALREADY_IN_TARGET_STATE, IncorrectTransition: R.INCORRECT_TRANSITION,
           TransitionFailed: R.STATE_TRANSITION_ERROR}
OK, FAILED = Result.RESULT_OK, Result.RESULT_OPERATION_FAILED
UNSUPPORTED = Result.RESULT_FEATURE_UNSUPPORTED


@dataclass
class Pending:
    """A queued lockstep request: ``done`` gets (result code, message, cancelled) when it
    ends; ``goal``: the SimulateSteps goal (None for StepSimulation)."""

    run: Lockstep
    done: Future
    goal: ServerGoalHandle | None = None


class SimulationStandard:
    """The standard's handlers on ``node`` (``handlers``, for ``services.create_services``), its
    SimulateSteps action server, and the queue of lockstep requests the node's stepping timer
    runs (:meth:`run`) while the twin is paused."""

    def __init__(self, node: TwinNode) -> None:
        self.node = node
        self.queue: deque[Pending] = deque()
        self.handlers: dict[str, Callable] = {
            "features": self._features, "get_state": self._get_state,
            "set_state": self._set_state, "reset_simulation": self._reset, "step": self._step}
        a = ACTIONS["simulate_steps"]
        # reentrant: a goal waits for the stepping timer while the server takes cancels
        self.action = ActionServer(node, a.type, a.name, self._simulate_steps,
                                   cancel_callback=lambda goal: CancelResponse.ACCEPT,
                                   callback_group=ReentrantCallbackGroup())

    def destroy(self) -> None:
        """End the queued requests and destroy the action server (before the node)."""
        self.abandon("the node is shutting down")
        if self.action is not None:
            self.action.destroy()
            self.action = None

    def custom_info(self) -> str:
        """GetSimulatorFeatures' custom_info: the step size and what resetting means."""
        twin = self.node.twin
        return (f"sawtooth_twin {__version__}; step_ns: {twin.dt_ns} (one step = "
                f"{twin.sim.dt:g} s of simulated time, {twin.scene.integrator.method}); "
                f"frames at {twin.publish_rate:g} Hz of simulated time, each ending on the "
                f"nearest whole step; reset: the state only (SCOPE_STATE), the time is not "
                f"reset: the clock goes on and stamps never go back")

    # ------------------------------------------------------------------ services
    def _features(self, request, response):
        response.features = SimulatorFeatures(features=list(FEATURES), spawn_formats=[],
                                              custom_info=self.custom_info())
        return response

    def _get_state(self, request, response):
        response.state = SimulationState(state=STATE_OF[self.node.run_state])
        unstable = self.node.twin.unstable
        response.result = Result(result=OK, error_message="" if unstable is None else
                                 f"unstable since t = {self.node.twin.time:.6f} s: {unstable}; "
                                 f"reset it")
        return response

    def _set_state(self, request, response):
        target = STATES.get(request.state.state)
        if target is None:
            response.result = Result(result=UNSUPPORTED, error_message=(
                f"state {request.state.state}: allowed STATE_STOPPED (0), STATE_PLAYING (1), "
                f"STATE_PAUSED (2), STATE_QUITTING (3); the twin has one world, its scene, "
                f"and does not load or unload worlds"))
            return response
        try:
            message = self.node.set_run_state(target)
        except TransitionRefused as exc:
            response.result = Result(result=REFUSED[type(exc)], error_message=str(exc))
        else:
            response.result = Result(result=OK, error_message=message)
        return response

    def _reset(self, request, response):
        scope = request.scope
        if scope != ResetSimulation.Request.SCOPE_STATE:
            response.result = Result(result=UNSUPPORTED, error_message=(
                f"scope {scope}: the twin resets the state only (SCOPE_STATE = 2); it does not "
                f"reset the time (SCOPE_TIME, also part of SCOPE_DEFAULT and SCOPE_ALL): its "
                f"clock goes on and stamps never go back; nothing is spawned (SCOPE_SPAWNED)"))
            return response
        response.result = Result(result=OK, error_message=self.node.reset())
        return response

    async def _step(self, request, response):
        code, message, _ = await self._request(request.steps)
        response.result = Result(result=code, error_message=message)
        return response

    async def _simulate_steps(self, goal: ServerGoalHandle):
        code, message, cancelled = await self._request(goal.request.steps, goal)
        if cancelled:
            goal.canceled()
        elif code == OK:
            goal.succeed()
        else:
            goal.abort()
        return SimulateSteps.Result(result=Result(result=code, error_message=message))

    # ------------------------------------------------------------------ lockstep
    def _request(self, steps: int, goal: ServerGoalHandle | None = None) -> Future:
        """A lockstep request of ``steps`` queued (or refused at once): its ``done`` future."""
        done = Future()
        node = self.node
        if node.run_state is not RunState.PAUSED:
            done.set_result((FAILED, f"the simulation is {node.run_state.value}: it steps only "
                                     f"while paused (SetSimulationState STATE_PAUSED)", False))
        elif node.twin.unstable is not None:
            done.set_result((FAILED, f"the simulation is unstable ({node.twin.unstable}); "
                                     f"reset it first", False))
        else:
            self.queue.append(Pending(Lockstep(node.twin, steps), done, goal))
        return done

    @property
    def busy(self) -> bool:
        """Lockstep requests are queued."""
        return bool(self.queue)

    def run(self, deadline: float) -> None:
        """Run the queued requests slice by slice, until none is left or ``deadline`` [s,
        time.monotonic] has passed: a cancelled goal ends before its next slice, a frame that
        ends is published, a goal gets its feedback after every slice."""
        node = self.node
        while self.queue and time.monotonic() < deadline:
            p = self.queue[0]
            if p.goal is not None and p.goal.is_cancel_requested:
                self._end(p, OK, f"cancelled after {self._progress(p)}", cancelled=True)
                continue
            framed = False
            if p.run.remaining:
                try:
                    framed = p.run.advance()
                except SimulationUnstable as exc:
                    node.failed(exc)
                    self.abandon(f"the simulation became unstable ({exc})")
                    return
                if not node.stepped(framed):  # duration reached: the node finishes
                    self.abandon("the duration was reached")
                    return
                if p.goal is not None:
                    p.goal.publish_feedback(SimulateSteps.Feedback(
                        completed_steps=p.run.completed, remaining_steps=p.run.remaining))
            if not p.run.remaining:
                if p.run.completed and not framed:
                    node.publish_clock()  # where the twin stands, between two frames
                self._end(p, OK, f"{p.run.steps} steps to t = {node.twin.time:.6f} s")

    def abandon(self, why: str) -> None:
        """End every queued request: RESULT_OPERATION_FAILED, ``why`` and how far it got."""
        while self.queue:
            p = self.queue[0]
            self._end(p, FAILED, f"interrupted after {self._progress(p)}: {why}")

    def _progress(self, p: Pending) -> str:
        return f"{p.run.completed} of {p.run.steps} steps (t = {self.node.twin.time:.6f} s)"

    def _end(self, p: Pending, code: int, message: str, *, cancelled: bool = False) -> None:
        self.queue.remove(p)
        p.done.set_result((code, message, cancelled))
