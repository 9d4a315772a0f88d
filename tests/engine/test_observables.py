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
    observe,
    post_collision_angles,
    signed_post_collision_angles,
)
from sawtooth_twin.studies.spec import apply_changes, scene_data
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


def test_signed_angle_convention():
    """From +y towards the inside of the channel from the wall hit: away from the right wall
    is -x, away from the left wall +x; leaving a long face along it, with the drift, is
    180 + 18 deg (beta = 72 deg) on either wall."""
    long = np.radians(18.0)
    ev = np.array([[0, 0, 0, -1.0, 0.0],                       # right wall, straight away
                   [1, 0, 0, 1.0, 0.0],                        # left wall, straight away
                   [2, 0, 0, 1.0, 0.0],                        # right wall, into its side
                   [3, 0, 0, 0.0, -1.0],                       # with the drift
                   [4, 0, 0, np.sin(long), -np.cos(long)],     # right long face, along it
                   [5, 0, 0, -np.sin(long), -np.cos(long)],    # left long face, along it
                   [6, 0, 0, 1.0, 1.0]])                       # right wall, back, into its side
    sides = np.array([1, -1, 1, 1, 1, -1, 1])
    gamma = signed_post_collision_angles(ev, sides)
    assert gamma == pytest.approx([90.0, 90.0, 270.0, 180.0, 198.0, 198.0, 315.0])
    assert np.minimum(gamma, 360.0 - gamma) == pytest.approx(post_collision_angles(ev))


def _standard_run(count: int, seconds: float) -> Simulator:
    scene = apply_changes(scene_data("standard"), {
        "particles.fill": None, "particles.count": count, "particles.initial_speed": 0.1,
        "integrator.method": "verlet", "integrator.dt": 2e-4})
    sim = Simulator(Scene.from_dict(scene))
    sim.run(seconds)
    return sim


def test_a_sphere_leaves_each_face_into_the_half_plane_the_face_allows():
    """Physics of the signed scale: a contact ends with the sphere moving away from the face,
    so on either wall a long face (18 deg off the axis) sends it into [18, 198] deg and a
    short face (across the axis, facing +y) into v_y > 0, outside (90, 270) deg. A side
    taken from the wrong wall would put half of them on the other side."""
    sim = _standard_run(20, 12.0)
    ev = sim.wall_events
    faces = sim.geometry.contact_faces(ev)
    sides = sim.geometry.contact_sides(ev)
    gamma = signed_post_collision_angles(ev, sides)
    for side in (1, -1):
        long = gamma[(faces == "long") & (sides == side)]
        short = gamma[(faces == "short") & (sides == side)]
        assert len(long) > 100 and len(short) > 30
        assert np.all((long >= 18.0 - 1.0) & (long <= 198.0 + 1.0))
        assert not np.any((short > 90.0 + 1.0) & (short < 270.0 - 1.0))


def test_contact_sides_are_the_walls_x_sign():
    sim = _standard_run(2, 0.0)
    w = sim.geometry.walls
    segs = np.arange(len(w.seg_len))
    verts = np.arange(len(w.arrays.vert_p))
    ev = np.zeros((len(segs) + len(verts), 7))
    ev[:, 5] = np.concatenate([segs, -1 - verts])
    want = np.sign(np.concatenate([w.seg_a[:, 0], w.arrays.vert_p[:, 0]]))  # no wall at x = 0
    assert np.array_equal(sim.geometry.contact_sides(ev), want)
    assert set(want) == {-1.0, 1.0}


def test_kinetic_energy_is_the_mean_per_sphere_after_the_warmup():
    """Against 0.5 m |v|^2 from the public velocities at every sample, summed here."""
    sim = _standard_run(30, 0.0)
    m, warmup, energies = sim.scene.particles.mass, 0.5, []
    while sim.time < 1.0 - 1e-9:
        sim.run_steps(sim.sample_steps)
        if sim.time >= warmup - 0.5 * sim.dt:
            energies.append(0.5 * m * float(np.sum(sim.velocities ** 2)) / 30)
    assert observe(sim, warmup)["kinetic_energy"] == pytest.approx(np.mean(energies), rel=1e-12)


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
