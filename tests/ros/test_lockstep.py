# SPDX-License-Identifier: MIT
"""Lockstep requests on the twin without ROS (what StepSimulation and SimulateSteps run): N
physics steps in slices, the frames that fall due on the way exactly those of a free run, bit
for bit, and the failure of the engine in the middle of a request."""
from __future__ import annotations

import numpy as np
import pytest

from sawtooth_twin import Scene, SimulationUnstable
from sawtooth_twin.resources import find_scene
from sawtooth_twin.ros.twin import STEP_SLICE, Lockstep, Twin, with_drive


@pytest.fixture(scope="module")
def standard():
    return Scene.from_yaml(find_scene("standard"))


def make_twin(scene, rate=30.0):
    return Twin(with_drive(scene, 0.0075, 5.0), publish_rate=rate, drift_window=3.0)


def run(request: Lockstep) -> list:
    """Run ``request`` to its end; the frames that ended on the way."""
    frames = []
    while request.remaining:
        if request.advance():
            frames.append(request.twin.frame())
    return frames


def test_stepping_by_k_gives_the_free_runs_frames_and_state_bit_for_bit(standard):
    free, stepped = make_twin(standard), make_twin(standard)
    reference = [free.advance_frame() for _ in range(12)]  # 0.4 s at 30 Hz: 40000 steps
    frames, clock = [], []
    for _ in range(40):
        frames += run(Lockstep(stepped, 1000))  # not a whole frame (3333 or 3334 steps)
        clock.append(stepped.time_ns)
    assert np.diff([0, *clock]).tolist() == [1000 * stepped.dt_ns] * 40  # integer ns
    assert [f.stamp_ns for f in frames] == [f.stamp_ns for f in reference]
    for mine, theirs in zip(frames, reference):
        for field in ("positions", "velocities", "rotation_vectors"):
            assert np.array_equal(getattr(mine, field), getattr(theirs, field)), field
        assert mine.kinetic_energy == theirs.kinetic_energy
    assert np.array_equal(stepped.sim.positions, free.sim.positions)
    assert np.array_equal(stepped.sim.velocities, free.sim.velocities)


def test_slices_stop_at_every_frame_end_and_after_at_most_STEP_SLICE_steps(standard):
    twin = make_twin(standard, rate=20.0)  # a frame every 5000 steps
    request = Lockstep(twin, 12_345)
    ends, framed = [], []
    while request.remaining:
        framed.append(request.advance())
        ends.append(twin.sim.step_count)
        assert request.completed + request.remaining == 12_345
    lengths = np.diff([0, *ends])
    assert lengths.max() <= STEP_SLICE and lengths.sum() == 12_345
    assert [e for e, f in zip(ends, framed) if f] == [5000, 10_000]
    assert ends[-1] == twin.sim.step_count == 12_345 and not framed[-1]


def test_no_steps_is_nothing_to_do(standard):
    twin = make_twin(standard)
    request = Lockstep(twin, 0)
    assert request.remaining == 0 and request.completed == 0 and twin.sim.step_count == 0


@pytest.mark.parametrize("steps", [-1, 1.5, True, "3"])
def test_a_step_count_that_is_not_a_whole_number_of_steps_is_refused(standard, steps):
    with pytest.raises(ValueError, match="allowed: a whole number >= 0"):
        Lockstep(make_twin(standard), steps)


def test_a_failure_in_the_middle_counts_the_steps_that_ran_and_stops_the_twin(standard):
    twin = make_twin(standard)
    run(Lockstep(twin, 2000))
    twin.sim.state.trans[2, 5, 0] = np.nan  # as test_twin's failure: the engine stops
    request = Lockstep(twin, 5000)
    with pytest.raises(SimulationUnstable):
        run(request)
    assert twin.unstable is not None
    assert request.completed == twin.sim.step_count - 2000 < 5000
    with pytest.raises(SimulationUnstable, match="reset it"):
        request.advance()
