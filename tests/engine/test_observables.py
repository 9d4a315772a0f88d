# SPDX-License-Identifier: MIT
"""Observables on synthetic data with known answers, and the engine's samples."""
import math

import numpy as np
import pytest

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.engine.observables import (
    contact_durations,
    drift_velocity,
    mean_estimate,
    post_collision_angles,
)
from tests.support import ROOT


def test_drift_velocity_recovers_slope_and_honest_error(rng):
    t = np.linspace(0, 100, 10001)
    slopes, errors = [], []
    for _ in range(200):
        y = -0.01 * t + np.cumsum(rng.normal(0, 1e-3, t.size))  # drift plus a random walk
        est = drift_velocity(t, y, blocks=10)
        slopes.append(est.mean)
        errors.append(est.stderr)
    slopes = np.array(slopes)
    assert np.mean(slopes) == pytest.approx(-0.01, abs=3 * np.std(slopes) / math.sqrt(200))
    # the block error estimates the real scatter of the estimate within ~30 %
    assert np.median(errors) == pytest.approx(np.std(slopes), rel=0.3)


def test_post_collision_angle_convention():
    ev = np.array([[0, 0, 0, 0.0, 1.0],    # along +y, against the drift: 0 deg
                   [1, 0, 0, 1.0, 0.0],    # across: 90 deg
                   [2, 0, 0, -1.0, -1.0],  # with the drift: 135 deg
                   [3, 0, 0, 0.0, -1.0]])  # straight with the drift: 180 deg
    assert post_collision_angles(ev) == pytest.approx([0.0, 90.0, 135.0, 180.0])


def test_contact_durations_and_mean():
    assert contact_durations(np.array([10, 20]), np.array([15, 40]), 1e-5) == \
        pytest.approx([5e-5, 2e-4])
    est = mean_estimate(np.array([1.0, 2.0, 3.0]))
    assert est.mean == 2.0 and est.stderr == pytest.approx(1 / math.sqrt(3))
    assert math.isnan(mean_estimate(np.array([])).mean)


def test_samples_are_the_sphere_mean_displacement_and_kinetic_energy():
    """The kernel's samples against the same quantities computed here from the public arrays."""
    sim = Simulator(Scene.from_yaml(ROOT / "config" / "scenes" / "standard.yaml"),
                    sample_interval=0.01)
    y0 = sim.unwrapped_positions[:, 1]
    for _ in range(3):
        sim.run(0.05)
        s = sim.samples[-1]
        v = sim.velocities
        assert s[0] == pytest.approx(sim.time, abs=1e-12)
        assert s[1] == pytest.approx(np.mean(sim.unwrapped_positions[:, 1] - y0), abs=1e-12)
        assert s[2] == pytest.approx(0.5 * sim.scene.particles.mass * np.sum(v * v), rel=1e-12)
    t = sim.samples[:, 0]
    assert len(t) == 16 and np.allclose(np.diff(t), 0.01)
    # a window is exactly that tail of the samples, at the run calls' chunk boundaries too
    for since in (-1.0, 0.0, 0.04, 0.05, 0.1, 0.135, 0.15, 1.0):
        tail = sim.samples[sim.samples[:, 0] >= since - 0.5 * sim.dt]
        assert np.array_equal(sim.samples_since(since), tail)
    tail = sim.samples[sim.samples[:, 0] >= 0.1 - 0.5 * sim.dt]  # 6 samples, 3 run calls
    assert sim.drift_velocity(since=0.1).mean == pytest.approx(
        (tail[-1, 1] - tail[0, 1]) / (tail[-1, 0] - tail[0, 0]), rel=1e-12)


def test_forget_drops_only_what_ended_before_the_times_it_is_given():
    """forget() against the logs as they were: what is left is exactly the rows of the chunks
    that reach the cut (every row after it among them), and the rest is gone."""
    sim = Simulator(Scene.from_yaml(ROOT / "config" / "scenes" / "standard.yaml"),
                    sample_interval=0.01)
    for _ in range(6):
        sim.run(0.05)  # a logged chunk per call
    samples, pairs, walls = sim.samples, sim.pair_events, sim.wall_events
    assert len(pairs) > 100 and len(walls) > 0  # the standard scene has both kinds
    cut_s, cut_e = 0.12, 0.2
    sim.forget(samples_before=cut_s, events_before=cut_e)
    step = cut_e / sim.dt
    kept = {"samples": sim.samples, "pair_events": sim.pair_events,
            "wall_events": sim.wall_events}
    # every row at or after the cut is kept, in order; rows before it only from the chunk
    # that straddles it (0.05 s of the run at most)
    for name, before, end, cut in (("samples", samples, 0, cut_s),
                                   ("pair_events", pairs, 3, step),
                                   ("wall_events", walls, 2, step)):
        after = kept[name]
        assert np.array_equal(after, before[len(before) - len(after):]), name
        assert np.all(before[before[:, end] >= cut] == after[after[:, end] >= cut]), name
        dropped = before[:len(before) - len(after)]
        assert len(dropped) > 0 and np.all(dropped[:, end] < cut), name
        early = 0.05 if name == "samples" else 0.05 / sim.dt
        assert np.all(after[:, end] >= cut - early), name
    assert sim.logged_rows() == {k: len(v) for k, v in kept.items()}
    assert np.array_equal(sim.samples_since(cut_s), samples[samples[:, 0] >= cut_s - sim.dt / 2])
