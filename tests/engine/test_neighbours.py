# SPDX-License-Identifier: MIT
"""The cell list gives the same pairs as brute force; overflow is reported and loses nothing; the
rebuild rule never misses a contact; growing the lists never stalls the event recording."""
import numpy as np
import pytest

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.engine.kernels.cell_list import build_neighbours
from sawtooth_twin.engine.neighbours import NeighbourList
from tests.support import R, scene_dict


def brute_force_pairs(pos, cutoff, period):
    pairs = set()
    for i in range(len(pos)):
        for j in range(i + 1, len(pos)):
            d = pos[i] - pos[j]
            if period:
                d[1] -= period * round(d[1] / period)
            if d @ d < cutoff ** 2:
                pairs.add((i, j))
    return pairs


def listed_pairs(nl: NeighbourList) -> set:
    """The pairs of the flat list, read through its row offsets (and checked against the
    explicit pair_i column)."""
    pairs = set()
    for i in range(len(nl.pair_start) - 1):
        for p in range(nl.pair_start[i], nl.pair_start[i + 1]):
            assert nl.pair_i[p] == i
            pairs.add((i, int(nl.pair_j[p])))
    assert len(pairs) == nl.pair_start[-1]  # no pair listed twice
    return pairs


def build(pos, cutoff, period, nl, track=False):
    return build_neighbours(pos, cutoff, period, nl.pair_start, nl.pair_i, nl.pair_j, track,
                            nl.pair_since, nl.spare_start, nl.spare_j, nl.spare_since)


@pytest.mark.parametrize("period", [0.0, 0.3, 0.045, 0.035])  # 0.035: fewer than 3 cells
def test_cell_list_equals_brute_force(rng, period):
    span = period if period else 0.3
    n = int(1000 * span)
    pos = np.column_stack([rng.uniform(-0.05, 0.05, n), rng.uniform(0, span, n)])
    nl = NeighbourList.empty(n, pair_capacity=64 * n)
    assert build(pos, 0.0144, period, nl)
    assert listed_pairs(nl) == brute_force_pairs(pos, 0.0144, period)


def test_overflow_is_reported_and_keeps_the_previous_list(rng):
    """A build that needs more room than the list has fails, and (tracking contacts) leaves the
    previous list and its contact start steps as they were."""
    pos = rng.uniform(0, 0.01, (50, 2))  # all 1225 pairs within the cutoff
    nl = NeighbourList.empty(50, pair_capacity=2000)
    spread = pos * 3.0  # fewer pairs: the list that is there when the overflow comes
    assert build(spread, 0.0144, 0.0, nl, track=True)
    k = int(nl.pair_start[-1])
    assert 0 < k < 1000
    nl.pair_since[:k] = np.arange(k)  # pretend every pair is a contact that began at step p
    small = NeighbourList.empty(50, pair_capacity=1000)
    for name in ("pair_start", "pair_i", "pair_j", "pair_since"):
        getattr(small, name)[:len(getattr(nl, name)[:1000])] = getattr(nl, name)[:1000]
    before = small.copy()
    assert not build(pos, 0.0144, 0.0, small, track=True)
    assert np.array_equal(small.pair_start, before.pair_start)
    for name in ("pair_i", "pair_j", "pair_since"):  # the entries in use
        assert np.array_equal(getattr(small, name)[:k], getattr(before, name)[:k]), name
    # grown, the same build succeeds and carries the start steps of the pairs still listed
    big = small.grown()
    assert big.pair_capacity == 2000
    assert build(pos, 0.0144, 0.0, big, track=True)
    assert listed_pairs(big) == brute_force_pairs(pos, 0.0144, 0.0)
    old_start = {tuple(ij): s for ij, s in zip(before.pairs(), before.pair_since[:k])}
    for (i, j), s in zip(big.pairs(), big.pair_since):
        assert s == old_start.get((int(i), int(j)), -1)


def test_rebuild_rule_keeps_every_contact_listed():
    sim = Simulator(Scene.from_dict(scene_dict(
        particles={"fill": 0.8},
        contacts={"particle": {"k_n": 1e4, "gamma_n": 5e3}, "wall": {"k_n": 1e4, "gamma_n": 1.3e4}},
        base={"mu_s": 0.5, "mu_d": 0.4}, drive={"amplitude": 0.0075, "frequency": 5.0},
        channel={"shape": "sawtooth", "cells": 4, "passage_width": 0.016, "depth": 0.0254})))
    period = sim.geometry.period
    for _ in range(10):
        sim.run(0.05)
        # the lists name the spheres by their kernel slots (engine/ordering.py)
        touching = brute_force_pairs(sim.kernel_state.trans[0], 2 * R, period)
        assert touching <= listed_pairs(sim.neighbours)
    assert sim.neighbours.builds[0] > 1


def converging_scene(seed=0):
    """49 spheres on a loose lattice (no pair within the list cutoff) flying towards its centre
    at 0.2 m/s: the pair list fills up while they pile into a cluster and bounce."""
    d = 2 * R
    grid = (np.arange(7) - 3) * 2.2 * d
    pos = np.array([(x, 0.15 + y) for x in grid for y in grid])
    rel = pos - [0.0, 0.15]
    dist = np.hypot(rel[:, 0], rel[:, 1])
    vel = -0.2 * rel / np.where(dist > 0, dist, 1.0)[:, None]
    return Scene.from_dict(scene_dict(
        seed=seed, particles={"positions": pos.tolist(), "velocities": vel.tolist()},
        contacts={"particle": {"k_n": 1e4, "gamma_n": 5e3}, "wall": {"k_n": 1e4, "gamma_n": 1.3e4}},
        channel={"shape": "straight", "width": 0.25, "length": 0.3}))


def test_growing_the_lists_during_a_run_loses_nothing_and_never_stalls():
    """Lists that start with room for 2 pairs, grown again and again while the run records its
    contacts, give the same trajectory and the same recorded contacts as lists with room to
    spare: growth is lossless (no contact start step forgotten), and the pair-event buffer
    follows the list's capacity (a buffer with less room than one step's possible events
    made the kernel stop with EVENTS_FULL for ever)."""
    reference = Simulator(converging_scene())
    assert reference.neighbours.pair_start[-1] == 0
    reference.run(0.3)
    assert len(reference.pair_events) > 20  # contacts ended and were recorded
    # room for 2 entries, and a pair-event buffer sized by the list alone
    sim = Simulator(converging_scene(), list_capacity=2, min_pair_events=1)
    assert sim.neighbours.pair_capacity == 2
    sim.run(0.3)
    assert sim.neighbours.pair_capacity >= 2 ** 6  # grown at least five times, mid-run
    assert reference.neighbours.pair_start[-1] > 2 ** 5
    assert np.array_equal(sim.positions, reference.positions)
    assert np.array_equal(sim.velocities, reference.velocities)
    assert np.array_equal(sim.pair_events, reference.pair_events)
    assert np.array_equal(sim.wall_events, reference.wall_events)
    assert sim.neighbours.builds[0] == reference.neighbours.builds[0]
