# SPDX-License-Identifier: MIT
"""A profile plan (Plan.profile, kernels/cycles.py, Simulator.stage_cycles) counts the cycles
of each stage of the running kernel and changes no number: its run is the plain plan's bit for
bit. (Named to be collected late: tests/kernel_prefetch.py compiles its plan ahead, last-needed
first, so the test loads it from the cache.)"""
import dataclasses

import numpy as np

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.engine.kernels.cycles import counter_hz
from sawtooth_twin.engine.kernels.layout import STAGES
from sawtooth_twin.resources import find_scene


def test_a_profile_plan_counts_the_stages_it_runs_and_changes_no_number():
    scene = Scene.from_yaml(find_scene("standard"))  # base friction: the separate passes
    plain = Simulator(scene)
    profiled = Simulator(scene, plan=dataclasses.replace(plain.plan, profile=True))
    plain.run(0.05)
    profiled.run(0.05)
    for name in ("trans", "rot", "image", "rolling", "slip_u", "wall_since"):
        assert np.array_equal(getattr(plain.state, name), getattr(profiled.state, name)), name
    assert np.array_equal(plain.pair_events, profiled.pair_events)
    assert np.array_equal(plain.samples, profiled.samples)
    counts = profiled.stage_cycles
    assert set(counts) == set(STAGES)
    ran = {"lists", "predict", "pairs", "walls", "accelerations", "correct", "finish", "samples"}
    assert all(counts[k] > 0 for k in ran), counts
    assert counts["settle"] == 0  # a settle plan's stage: not this scene's
    assert set(plain.stage_cycles.values()) == {0}  # no counter in a plain kernel


def test_the_counter_rate_is_measured():
    hz = counter_hz(0.05)
    assert np.isfinite(hz) and hz > 0
