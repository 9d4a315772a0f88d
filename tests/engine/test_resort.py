# SPDX-License-Identifier: MIT
"""Re-sorting the spheres in memory (engine/ordering.py) is invisible: the user's numbers,
arrays, events, errors and physics are those of a run without it, to rounding.

Every fixture numbers its spheres against their places (shuffled, or reversed), so the
re-sort really permutes them; each test checks that it did (a test of a run whose order never
changed could pass without the permutation working).
"""
import functools

import numpy as np
import pytest

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.engine.kernels.cell_list import build_neighbours
from sawtooth_twin.engine.kernels.reorder import resort_spheres
from sawtooth_twin.engine.ordering import RESORT_STEPS
from sawtooth_twin.errors import SimulationUnstable
from tests.engine.test_energy import energy_drift, random_gas
from tests.reference import hertz_collision, undamped_hertz_duration
from tests.support import MASS, TABLE_I, R, scene_dict

D = 2 * R
# 0.1 s = 10,000 steps, 10 re-sorts. Sums of forces taken in another order differ in the last
# bit, and the shaken, frictional pile amplifies that about tenfold per 0.1 s: measured at
# 0.1 s, positions 3e-17 m and velocities 6e-15 m/s apart (gear5). The tolerances leave three
# orders of magnitude for other CPUs; a sphere given another's data would be millimetres off.
HORIZON = 0.1
POS_TOL = 1e-13  # [m]
VEL_TOL = 1e-11  # [m/s] (and rad/s x R for the spins)
STACK_TOL = (1e-10, 1e-10, 1e-10, 1e-6)  # of a stack level's largest entry, levels 0-2, 3-5


def slots_changed(sim: Simulator) -> bool:
    return sim.order.sorts[0] > 0 and not np.array_equal(sim.order.ids,
                                                          np.arange(len(sim.order.ids)))


@functools.lru_cache(maxsize=None)
def shuffled_scene(method: str) -> Scene:
    """The standard scene's physics (drive, base friction, sawtooth walls; 3 cells, 38
    spheres), its spheres placed as the engine places them but numbered at random."""
    blocks = dict(
        contacts={"particle": {"k_n": 1e4, "gamma_n": 5e3}, "wall": {"k_n": 1e4, "gamma_n": 1.3e4}},
        base={"mu_s": 0.5, "mu_d": 0.4}, drive={"amplitude": 0.0075, "frequency": 5.0},
        channel={"shape": "sawtooth", "cells": 3, "passage_width": 0.016, "depth": 0.0254},
        integrator={"method": method})
    placed = Simulator(Scene.from_dict(scene_dict(seed=3, particles={"fill": 0.6}, **blocks)))
    pos = placed.positions[np.random.default_rng(5).permutation(placed.scene.particles.count)]
    return Scene.from_dict(scene_dict(
        seed=3, particles={"positions": pos.tolist(), "tracer_fraction": 0.2}, **blocks))


@functools.lru_cache(maxsize=None)
def runs(method: str) -> tuple[Simulator, Simulator]:
    """The shuffled scene run for HORIZON with the re-sort on and off."""
    on = Simulator(shuffled_scene(method), resort=True)
    off = Simulator(shuffled_scene(method), resort=False)
    on.run(HORIZON)
    off.run(HORIZON)
    return on, off


@pytest.mark.parametrize("method", ["gear5", "verlet"])
def test_resort_permutes_the_slots_and_only_them(method):
    on, off = runs(method)
    assert slots_changed(on) and on.order.sorts[0] <= on.step_count // RESORT_STEPS
    assert off.order.sorts[0] == 0
    assert np.array_equal(off.order.ids, np.arange(len(off.order.ids)))
    # the kernel's arrays are the user's in slot order, and not the user's order
    slots = on.kernel_state
    assert np.array_equal(slots.trans[0], on.positions[on.order.ids])
    assert not np.array_equal(slots.trans[0], on.positions)
    assert sorted(on.order.ids) == list(range(len(on.order.ids)))


@pytest.mark.parametrize("method", ["gear5", "verlet"])
def test_every_output_is_in_the_users_order(method):
    on, off = runs(method)
    assert on.step_count == off.step_count
    for name in ("positions", "unwrapped_positions"):
        np.testing.assert_allclose(getattr(on, name), getattr(off, name), rtol=0, atol=POS_TOL)
    np.testing.assert_allclose(on.velocities, off.velocities, rtol=0, atol=VEL_TOL)
    np.testing.assert_allclose(on.spins * R, off.spins * R, rtol=0, atol=VEL_TOL)
    np.testing.assert_allclose(on.spin_angles, off.spin_angles, rtol=0, atol=POS_TOL / R)
    assert np.array_equal(on.tracers, off.tracers)
    # the state view, array by array
    a, b = on.state, off.state
    for k in range(a.trans.shape[0]):
        # level k holds dt^k/k! x^(k), against the largest entry of its level: the contacts'
        # stiffness amplifies rounding in the force's derivatives (measured at levels 0-2 up
        # to 2e-13, at 3-5 up to 2e-8 of the level's largest entry)
        rel = STACK_TOL[min(k, 3)]
        for stack_a, stack_b in ((a.trans, b.trans), (a.rot, b.rot)):
            np.testing.assert_allclose(stack_a[k], stack_b[k], rtol=0,
                                       atol=rel * np.abs(stack_b[k]).max())
    for name in ("image", "rolling", "wall_since"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    np.testing.assert_allclose(a.anchor, b.anchor, rtol=0, atol=POS_TOL / R)
    np.testing.assert_allclose(a.wall_last, b.wall_last, rtol=0, atol=POS_TOL)
    # the contact log: the same contacts of the same spheres at the same steps
    assert len(off.pair_events) > 20 and len(off.wall_events) > 5
    assert np.array_equal(on.pair_events, off.pair_events)
    wa, wb = on.wall_events, off.wall_events
    assert np.array_equal(wa[:, [0, 1, 2, 5, 6]], wb[:, [0, 1, 2, 5, 6]])
    np.testing.assert_allclose(wa[:, 3:5], wb[:, 3:5], rtol=0, atol=VEL_TOL)
    # samples: sums over the spheres, taken in another order
    np.testing.assert_allclose(on.samples, off.samples, rtol=1e-12, atol=1e-15)


def test_reruns_are_bit_identical_with_resort_however_the_run_is_cut():
    def run(chunks):
        sim = Simulator(shuffled_scene("gear5"), resort=True)
        for seconds in chunks:
            sim.run(seconds)
        return sim
    a, b = run([0.05, 0.05]), run([0.013, 0.07, 0.017])
    assert slots_changed(a)
    assert np.array_equal(a.order.ids, b.order.ids)
    for name in ("positions", "velocities", "spins"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert np.array_equal(a.pair_events, b.pair_events)
    assert np.array_equal(a.wall_events, b.wall_events)


def test_set_state_takes_the_users_order():
    on, _ = runs("gear5")
    other = Simulator(shuffled_scene("gear5"), resort=False)
    other.set_state(on.state)
    assert other.step_count == on.step_count
    for name in ("positions", "velocities", "spins"):
        assert np.array_equal(getattr(other, name), getattr(on, name)), name
    # and a re-sorting simulator takes a state in the user's order into its own slots
    again = Simulator(shuffled_scene("gear5"), resort=True)
    again.run(0.02)
    assert slots_changed(again) and not np.array_equal(again.order.ids, on.order.ids)
    again.set_state(on.state)
    assert np.array_equal(again.positions, on.positions)


def test_the_state_view_is_live_and_errors_name_the_users_sphere():
    sim = Simulator(shuffled_scene("gear5"), resort=True)
    sim.run(0.02)
    assert slots_changed(sim)
    victim = int(sim.order.ids[0])  # a sphere whose slot is not its number
    assert victim != 0
    view = sim.state
    np.testing.assert_array_equal(view.trans[0], sim.positions)
    sim.run(0.001)
    np.testing.assert_array_equal(view.trans[0], sim.positions)  # refreshed by the run
    view.trans[3, victim, 0] = np.nan
    with pytest.raises(SimulationUnstable) as err:
        sim.run(0.01)
    assert err.value.particle == victim
    assert np.all(np.isfinite(sim.positions))  # restored


@pytest.mark.parametrize("method", ["gear5", "verlet"])
def test_two_spheres_numbered_against_their_places_collide_as_without_resort(method):
    """Sphere 0 above sphere 1: the re-sort swaps their slots. With one contact force per
    sphere there is no sum to reorder, so the run is bit-identical to one without re-sort,
    and the restitution is the scipy reference's."""
    v, gamma_n, gap = 0.5, TABLE_I["gamma_n"], 0.03
    scene = Scene.from_dict(scene_dict(
        particles={"positions": [[0.0, D + gap], [0.0, 0.0]],
                   "velocities": [[0.0, -v / 2], [0.0, v / 2]]},
        contacts={"particle": {"k_n": TABLE_I["k_n"], "gamma_n": gamma_n}},
        integrator={"method": method}))
    seconds = gap / v + 4 * undamped_hertz_duration(v, k_n=TABLE_I["k_n"], m_eff=MASS / 2, d=D)
    sims = {}
    for resort in (True, False):
        sims[resort] = Simulator(scene, resort=resort)
        sims[resort].run(seconds)
    on, off = sims[True], sims[False]
    assert list(on.order.ids) == [1, 0] and on.order.sorts[0] > 0
    for name in ("positions", "velocities"):
        assert np.array_equal(getattr(on, name), getattr(off, name)), name
    assert np.array_equal(on.pair_events, off.pair_events) and len(on.pair_events) == 1
    assert on.pair_events[0, :2].tolist() == [0, 1]
    e_ref, t_ref = hertz_collision(v, k_n=TABLE_I["k_n"], gamma_n=gamma_n, m_eff=MASS / 2, d=D)
    e = (on.velocities[0, 1] - on.velocities[1, 1]) / v
    assert 0.0 < e < 1.0
    assert abs(e - e_ref) < 1e-4  # of the approach speed, as tests/engine/test_collisions.py
    assert abs(on.contact_durations()[0] - t_ref) <= 2e-5  # whole steps


def test_undamped_gas_conserves_energy_while_resorted(rng):
    channel = {"shape": "straight", "width": 0.12, "length": 0.3}
    pos, vel = random_gas(rng, 80, channel)  # numbered at random
    sim = Simulator(Scene.from_dict(scene_dict(
        particles={"positions": pos.tolist(), "velocities": vel.tolist()},
        contacts={"particle": {"k_n": TABLE_I["k_n"], "gamma_n": 0.0},
                  "wall": {"k_n": TABLE_I["k_n"], "gamma_n": 0.0}},
        channel=channel)), resort=True)
    drift = energy_drift(sim, 10, 0.05)
    assert slots_changed(sim) and sim.order.sorts[0] >= 10
    assert len(sim.pair_events) > 50
    assert drift < 1e-6  # the bound of test_energy.py's gear5 gas


def test_resort_kernel_moves_every_array_and_keeps_the_contact_history(rng):
    n, period = 300, 0.5
    pos = np.column_stack([rng.uniform(-0.05, 0.05, n), rng.uniform(0.0, period, n)])
    tr = rng.normal(size=(6, n, 2))
    tr[0] = pos
    rot = rng.normal(size=(6, n, 2))
    anchor, slip_u, wall_last = (rng.normal(size=(n, c)) for c in (2, 2, 4))
    image = rng.integers(-3, 3, n)
    rolling = rng.random(n) < 0.5
    wall_since = rng.integers(-1, 100, n)
    before = [a.copy() for a in (tr, rot, anchor, image, rolling, slip_u, wall_since, wall_last)]
    cap = 20 * n
    start, pi, pj, since = (np.zeros(n + 1, np.int64), np.zeros(cap, np.int64),
                            np.zeros(cap, np.int64), np.full(cap, -1, np.int64))
    spare = (np.zeros(n + 1, np.int64), np.zeros(cap, np.int64), np.zeros(cap, np.int64))
    assert build_neighbours(pos, 0.0132, period, start, pi, pj, False, since, *spare)
    m = start[n]
    assert m > 100
    since[:m] = rng.integers(-1, 1000, m)
    old_pairs = {(int(pi[p]), int(pj[p])): int(since[p]) for p in range(m)}
    pair_ev = np.zeros((10, 4))
    pair_ev[:3, :2] = [[0, 1], [5, 9], [n - 1, 2]]
    wall_ev = np.zeros((10, 7))
    wall_ev[:2, 0] = [3, n - 2]
    ids = np.arange(n, dtype=np.int64)
    resort_spheres((tr, rot, anchor, image, rolling, slip_u, wall_since, wall_last), ids,
                   0.0132, period, (start, pi, pj, since, *spare),
                   (pair_ev, np.array([3]), wall_ev, np.array([2])))
    assert sorted(ids) == list(range(n)) and not np.array_equal(ids, np.arange(n))
    for old, new in zip(before, (tr, rot, anchor, image, rolling, slip_u, wall_since,
                                 wall_last)):
        axis = 1 if old.ndim == 3 else 0
        assert np.array_equal(new, np.take(old, ids, axis=axis))
    # slots in cell order along y: a sphere's y cell never falls
    cells = np.floor(tr[0, :, 1] / 0.0132)
    assert np.all(np.diff(cells) >= 0)
    # the same pairs, by the spheres' numbers, with the same history, in valid rows i < j
    assert start[n] == m and np.all(pi[:m] < pj[:m])
    assert all(np.all(pi[start[i]:start[i + 1]] == i) for i in range(n))
    new_pairs = {tuple(sorted((int(ids[pi[p]]), int(ids[pj[p]])))): int(since[p])
                 for p in range(m)}
    assert new_pairs == old_pairs
    assert [sorted(ids[pair_ev[k, :2].astype(int)]) for k in range(3)] == [[0, 1], [5, 9],
                                                                          [2, n - 1]]
    assert ids[wall_ev[:2, 0].astype(int)].tolist() == [3, n - 2]
