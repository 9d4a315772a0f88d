# SPDX-License-Identifier: MIT
"""Same scene and seed: bit-identical trajectories. Another seed: another placement."""
import numpy as np

from sawtooth_twin import Scene, Simulator
from tests.support import scene_dict


def standard_like(seed, method="gear5"):
    return Scene.from_dict(scene_dict(
        seed=seed, particles={"fill": 0.6, "tracer_fraction": 0.1},
        contacts={"particle": {"k_n": 1e4, "gamma_n": 5e3}, "wall": {"k_n": 1e4, "gamma_n": 1.3e4}},
        base={"mu_s": 0.5, "mu_d": 0.4}, drive={"amplitude": 0.0075, "frequency": 5.0},
        channel={"shape": "sawtooth", "cells": 3, "passage_width": 0.016, "depth": 0.0254},
        integrator={"method": method}))


def trajectory(scene, chunks):
    sim = Simulator(scene)
    out = []
    for seconds in chunks:
        sim.run(seconds)
        out.append(np.concatenate([sim.positions, sim.velocities, sim.spins]))
    return np.array(out), sim


def test_same_seed_bit_identical_even_when_run_in_other_chunks():
    a, sim_a = trajectory(standard_like(3), [0.25, 0.25])
    b, sim_b = trajectory(standard_like(3), [0.1, 0.15, 0.2, 0.05])
    assert np.array_equal(a[-1], b[-1])
    assert np.array_equal(sim_a.tracers, sim_b.tracers)
    assert np.array_equal(sim_a.pair_events, sim_b.pair_events)


def test_other_seed_other_start():
    a = Simulator(standard_like(3))
    b = Simulator(standard_like(4))
    assert not np.array_equal(a.positions, b.positions)
