# SPDX-License-Identifier: MIT
"""The twin's run states and the changes between them it allows, without ROS."""
from __future__ import annotations

import itertools

import pytest

from sawtooth_twin.ros.run_state import (
    AlreadyInState,
    IncorrectTransition,
    RunState,
    TransitionFailed,
    check_transition,
)

P, A, S, Q = RunState.PLAYING, RunState.PAUSED, RunState.STOPPED, RunState.QUITTING
RUNNING = (P, A, S)  # the states a twin that answers can be in


@pytest.mark.parametrize("current,target", [
    (P, A), (P, S), (P, Q), (A, P), (A, S), (A, Q), (S, P), (S, Q)])
def test_allowed_changes(current, target):
    check_transition(current, target, unstable=None)  # raises nothing


@pytest.mark.parametrize("state", RUNNING)
def test_asking_for_the_state_it_is_in_is_refused_as_already_there(state):
    with pytest.raises(AlreadyInState, match=f"is {state.value} already"):
        check_transition(state, state, unstable=None)
    with pytest.raises(AlreadyInState):  # also when it failed: nothing to do
        check_transition(state, state, unstable="a sphere left the channel")


def test_pausing_a_stopped_twin_is_an_incorrect_transition_that_names_the_way_round():
    with pytest.raises(IncorrectTransition, match="pause the playing simulation and reset it"):
        check_transition(S, A, unstable=None)


def test_an_unstable_twin_plays_only_after_a_reset_but_may_be_paused_stopped_or_quit():
    with pytest.raises(TransitionFailed, match=r"unstable \(boom\); reset it first"):
        check_transition(A, P, unstable="boom")
    with pytest.raises(TransitionFailed):
        check_transition(S, P, unstable="boom")
    for current, target in itertools.product(RUNNING, (A, S, Q)):
        if current is not target and (current, target) != (S, A):
            check_transition(current, target, unstable="boom")
