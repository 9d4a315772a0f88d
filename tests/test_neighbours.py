"""The cell list gives the same pairs as brute force; the rebuild rule never misses a contact."""
import numpy as np
import pytest

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.kernels.cell_list import build_neighbours

from conftest import R, scene_dict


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


def listed_pairs(nbr, count):
    return {(i, int(nbr[i, q])) for i in range(len(count)) for q in range(count[i])}


@pytest.mark.parametrize("period", [0.0, 0.3, 0.045, 0.035])  # 0.035: fewer than 3 cells
def test_cell_list_equals_brute_force(rng, period):
    span = period if period else 0.3
    n = int(1000 * span)
    pos = np.column_stack([rng.uniform(-0.05, 0.05, n), rng.uniform(0, span, n)])
    nbr = np.zeros((n, 64), np.int64)
    count = np.zeros(n, np.int64)
    start = np.full((n, 64), -1, np.int64)
    assert build_neighbours(pos, 0.0144, period, nbr, count, False, start)
    assert listed_pairs(nbr, count) == brute_force_pairs(pos, 0.0144, period)


def test_overflow_is_reported_not_truncated_silently(rng):
    pos = rng.uniform(0, 0.01, (50, 2))
    nbr = np.zeros((50, 4), np.int64)
    assert not build_neighbours(pos, 0.0144, 0.0, nbr, np.zeros(50, np.int64), False,
                                np.zeros((50, 4), np.int64))


def test_rebuild_rule_keeps_every_contact_listed():
    sim = Simulator(Scene.from_dict(scene_dict(
        particles={"fill": 0.8},
        contacts={"particle": {"k_n": 1e4, "gamma_n": 5e3}, "wall": {"k_n": 1e4, "gamma_n": 1.3e4}},
        base={"mu_s": 0.5, "mu_d": 0.4}, drive={"amplitude": 0.0075, "frequency": 5.0},
        channel={"shape": "sawtooth", "cells": 4, "passage_width": 0.016, "depth": 0.0254})))
    period = sim.geometry.period
    for _ in range(10):
        sim.run(0.05)
        touching = brute_force_pairs(sim.positions, 2 * R, period)
        assert touching <= listed_pairs(sim.neighbours.nbr, sim.neighbours.count)
    assert sim.neighbours.builds[0] > 1
