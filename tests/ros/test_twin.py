# SPDX-License-Identifier: MIT
"""The twin's logic without ROS: frames on whole steps, command validation, response of the
spheres to the drive, failure and reset."""
import math

import numpy as np
import pytest

from sawtooth_twin import Scene, SceneError, SimulationUnstable
from sawtooth_twin.engine.bounds import DRIVE_BOUNDS
from sawtooth_twin.engine.scene import Drive
from sawtooth_twin.engine.simulator import Simulator
from sawtooth_twin.resources import find_scene, load_yaml
from sawtooth_twin.ros.commands import COMMAND_RANGES, checked_value
from sawtooth_twin.ros.twin import CommandRejected, Twin, with_drive


@pytest.fixture(scope="module")
def standard():
    return Scene.from_yaml(find_scene("standard"))


def make_twin(scene, rate=30.0, amplitude=0.0075):
    return Twin(with_drive(scene, amplitude, 5.0), publish_rate=rate, drift_window=3.0)


def test_frames_end_on_whole_steps_at_the_rate(standard):
    twin = make_twin(standard)
    stamps = [twin.advance_frame().stamp_ns for _ in range(31)]
    # 30 Hz at dt = 10 us: 3333 or 3334 steps a frame, exactly 1 s after 30 frames
    assert set(np.diff([0, *stamps])) <= {33330000, 33340000}
    assert stamps[29] == 1_000_000_000
    twin.set_publish_rate(100.0)
    t0 = twin.time_ns
    assert [twin.advance_frame().stamp_ns - t0 for _ in range(3)] == [10**7, 2 * 10**7, 3 * 10**7]


@pytest.mark.parametrize("name,value", [
    ("amplitude", math.nan), ("amplitude", math.inf), ("amplitude", -0.001), ("amplitude", 1.5),
    ("frequency", -1.0), ("frequency", 1e3), ("frequency", "5"), ("frequency", True),
    ("phase", 0.1)])
def test_bad_commands_are_refused_naming_the_range_and_change_nothing(standard, name, value):
    twin = make_twin(standard)
    twin.advance_frame()
    before = twin.sim.drive, twin.sim.drive_phase()
    with pytest.raises(CommandRejected) as err:
        twin.command(name, value)
    assert "allowed" in str(err.value)
    assert (twin.sim.drive, twin.sim.drive_phase()) == before
    twin.advance_frame()  # and the twin runs on


def test_scenes_commands_and_set_drive_take_the_drive_bounds_from_one_table(standard):
    """A drive value just above its bound in ``DRIVE_BOUNDS`` is refused by the scene parser,
    by a twin command and by ``Simulator.set_drive``, each naming the same range; the bound
    itself is accepted by the parser and the command check."""
    sim = Simulator(standard)
    twin = make_twin(standard)
    scene_yaml = load_yaml(find_scene("standard").read_text(), source="standard")
    for name, b in DRIVE_BOUNDS.items():
        other = {"amplitude": 0.0, "frequency": 5.0}
        over = {**other, name: b.hi * (1 + 1e-6)}
        in_scene = rf"drive\.{name} = .* \[0\.0, {b.hi}\] {b.unit}"
        with pytest.raises(SceneError, match=in_scene):
            Scene.from_dict({**scene_yaml, "drive": over})
        with pytest.raises(SceneError, match=in_scene):
            sim.set_drive(**over)
        with pytest.raises(CommandRejected, match=rf"{name} = .* \[0, {b.hi:g}\]"):
            twin.command(name, over[name])
        at = {**other, name: b.hi}
        assert Scene.from_dict({**scene_yaml, "drive": at}).drive == Drive(**at)
        assert checked_value(name, b.hi, *COMMAND_RANGES[name]) == b.hi
    assert sim.drive == standard.drive and twin.sim.drive == Drive(0.0075, 5.0)


def test_command_the_engine_cannot_resolve_is_refused(standard):
    twin = make_twin(standard)
    with pytest.raises(CommandRejected, match="too soft") as err:
        twin.command("frequency", 30.0)  # 7.5 mm at 30 Hz: impacts at 2.9 m/s
    assert "0.0075 m at 30 Hz" in str(err.value)
    assert twin.sim.drive.frequency == 5.0
    twin.command("amplitude", 0.001)
    assert twin.command("frequency", 30.0).frequency == 30.0  # 1 mm at 30 Hz is fine


def test_drive_commands_move_the_spheres_as_they_should(standard):
    """A larger amplitude raises the drift (the paper's Fig. 6); zero amplitude stops the plate
    and damped collisions bring the spheres to rest (slowly: the standard's spheres are nearly
    elastic, e = 0.89, and their kinetic energy falls below 1e-3 of the driven one after about
    3.5 s, 5e-4 after 5 s)."""
    drift = {}
    for amplitude in (0.004, 0.012):
        twin = make_twin(standard)
        for _ in range(60):
            twin.advance_frame()
        twin.command("amplitude", amplitude)
        for _ in range(90):
            frame = twin.advance_frame()
        drift[amplitude] = frame.drift
    assert drift[0.012] < 2 * drift[0.004] < 0  # towards -y, and much faster
    driven = frame.kinetic_energy
    twin.command("amplitude", 0.0)
    for _ in range(150):
        frame = twin.advance_frame()
    assert frame.kinetic_energy < 1e-3 * driven
    assert np.abs(frame.velocities).max() < 0.05


def test_failure_stops_the_twin_until_reset_and_the_clock_goes_on(standard):
    twin = make_twin(standard)
    twin.advance_frame()
    twin.sim.state.trans[2, 5, 0] = np.nan
    with pytest.raises(SimulationUnstable):
        twin.advance_frame()
    assert twin.unstable and "NaN" in twin.unstable
    with pytest.raises(SimulationUnstable, match="reset"):
        twin.advance_frame()
    t = twin.time_ns
    twin.reset()
    assert twin.unstable is None and twin.time_ns == t
    frame = twin.advance_frame()
    assert frame.stamp_ns > t and np.all(np.isfinite(frame.positions))
    assert frame.positions == pytest.approx(make_twin(standard).advance_frame().positions)


def test_a_long_running_twin_keeps_no_event_and_only_its_longest_window_of_samples(standard):
    """The twin reads no contact event and the drift samples of at most the longest window:
    after every frame the logs hold the events of that frame alone (before the fix they held
    every event since the start: twin_node grew by 0.55 GB in a simulated hour)."""
    twin = make_twin(standard)
    for _ in range(45):  # 1.5 s
        start = twin.sim.step_count
        twin.advance_frame()
        rows = twin.sim.logged_rows()
        ends = np.concatenate([twin.sim.pair_events[:, 3], twin.sim.wall_events[:, 2]])
        assert np.all(ends >= start), "an event of an earlier frame was kept"
        assert rows["samples"] == pytest.approx(twin.sim.time / 0.01, abs=1)
    # the same 1.5 s in a plain simulator (which keeps its logs) has thousands of events
    sim = Simulator(with_drive(standard, 0.0075, 5.0), sample_interval=0.01)
    sim.run(twin.sim.time)
    assert len(sim.pair_events) > 1000 and len(sim.pair_events) > 100 * rows["pair_events"]
