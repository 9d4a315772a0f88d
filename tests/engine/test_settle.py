# SPDX-License-Identifier: MIT
"""Settle plans (scenes without base friction, from SETTLE_MIN_SPHERES spheres, either integrator)
keep the stacks corrected between steps and advance each step in one pass: the numbers must be
those of the separate passes bit for bit, in any chunking, through wraps, rebuilds and
re-sorts."""
import dataclasses

import numba
import numpy as np
import pytest

from bench.lammps.workload import Workload
from sawtooth_twin import Scene, Simulator
from sawtooth_twin.engine.kernels.jit import JIT_OPTIONS
from sawtooth_twin.engine.kernels.step import SUSPECT
from sawtooth_twin.engine.plan import SETTLE_MIN_SPHERES, Plan
from sawtooth_twin.errors import SimulationUnstable


def _record(sim: Simulator) -> dict:
    s = sim.state
    return {"trans": s.trans, "image": s.image, "wall_since": s.wall_since,
            "wall_last": s.wall_last, "pair_events": sim.pair_events,
            "wall_events": sim.wall_events, "samples": sim.samples,
            "builds": sim.neighbours.builds.copy(), "sorts": sim.order.sorts.copy()}


METHODS = pytest.mark.parametrize("method", ["verlet", "gear5"])


@METHODS
def test_one_pass_per_step_gives_the_separate_passes_numbers_bit_for_bit(method):
    # the shared LAMMPS workload: straight periodic corridor, drive, pairs, walls, no base
    scene = Scene.from_dict(Workload(count=SETTLE_MIN_SPHERES + 44).scene_dict(method))
    plan = Plan.of(scene)
    assert plan.settle  # chosen for this size
    settled = Simulator(scene)
    separate = Simulator(scene, plan=dataclasses.replace(plan, settle=False))
    for seconds in (0.1, 0.0537, 0.1463):  # call boundaries at odd steps
        settled.run(seconds)
    separate.run(0.3)
    a, b = _record(settled), _record(separate)
    for key in a:
        assert np.array_equal(a[key], b[key]), key
    # the run went through what the one pass handles apart from the plain step
    assert np.any(a["image"] != 0) and a["builds"][0] > 10 and a["sorts"][0] > 0
    assert len(a["pair_events"]) > 100 and len(a["wall_events"]) > 10


@METHODS
def test_a_sphere_that_wraps_while_it_touches_a_sawtooth_wall_feels_the_wall_where_it_is(method):
    """The one pass counts wraps and wraps after its loop: the wrapped sphere's evaluation
    point must then be taken again, or its wall forces are computed at the old image (in a
    sawtooth channel, where the wall depends on y, that changes the numbers)."""
    data = Workload(count=20).scene_dict(method)  # its contacts, drive and integrator
    data["channel"] = {"shape": "sawtooth", "cells": 3, "passage_width": 0.016,
                       "depth": 0.0254, "beta_deg": 72.0}
    r = data["particles"]["radius"]
    probe = Simulator(Scene.from_dict({**data, "particles": {
        "radius": r, "density": data["particles"]["density"], "positions": [[0.0, 0.01]]}}))
    length = probe.geometry.period
    # one sphere about to hit the right wall 0.15 mm (50 steps) before the corridor's end
    y = length - 1.5e-4
    lo, hi = 0.0, float(probe.geometry.right_profile(np.array([y]))[0])
    for _ in range(60):  # the x at which it clears the wall by 1 um
        x = 0.5 * (lo + hi)
        lo, hi = (x, hi) if probe.geometry.clearance(np.array([[x, y]]))[0] > r + 1e-6 else (lo, x)
    x = lo
    data["particles"] = {"radius": r, "density": data["particles"]["density"],
                         "positions": [[x, y], [0.0, length / 2]],
                         "velocities": [[0.2, 0.3], [0.0, 0.0]]}
    scene = Scene.from_dict(data)
    plan = Plan.of(scene)  # the first test's two plans, forced on two spheres
    settled = Simulator(scene, plan=dataclasses.replace(plan, settle=True))
    separate = Simulator(scene, plan=dataclasses.replace(plan, settle=False))
    settled.run(0.01)
    separate.run(0.01)
    assert settled.state.image[0] == 1 and len(settled.wall_events) >= 1  # wrapped in contact
    a, b = _record(settled), _record(separate)
    for key in a:
        assert np.array_equal(a[key], b[key]), key


@METHODS
@pytest.mark.parametrize("speed, words", [(np.nan, "NaN"), (30.0, "runaway")])
def test_the_one_pass_stops_at_the_separate_passes_step_and_sphere(method, speed, words):
    scene = Scene.from_dict(Workload(count=SETTLE_MIN_SPHERES + 44).scene_dict(method))
    errors = []
    for settle in (True, False):
        sim = Simulator(scene, plan=dataclasses.replace(Plan.of(scene), settle=settle))
        sim.run(0.01)
        sim.state.trans[1, 77, 1] = speed * sim.dt  # [m/s] x dt: the scaled velocity
        with pytest.raises(SimulationUnstable, match=words) as err:
            sim.run(0.01)
        errors.append((err.value.particle, err.value.time, str(err.value)))
    assert errors[0] == errors[1] and errors[0][0] == 77


@METHODS
def test_a_settle_plan_needs_a_scene_without_base_friction(method):
    with pytest.raises(ValueError, match="without base friction"):
        Plan(method, True, True, True, True, True, True, settle=True)
    assert Plan(method, True, True, False, True, True, True, settle=True).settle
    small = Scene.from_dict(Workload(count=SETTLE_MIN_SPHERES - 1).scene_dict(method))
    assert not Plan.of(small).settle
    assert Plan.of(Scene.from_dict(Workload(count=SETTLE_MIN_SPHERES).scene_dict(method))).settle


@numba.njit(**{**JIT_OPTIONS, "cache": False})
def _missed(dx, dy, bound, fraction):
    """How many (dx[k], dy[k]) pass the one pass's exact check (dx^2 + dy^2 > bound) with
    neither column's square above fraction x bound, in the kernels' arithmetic."""
    missed = 0
    for k in range(dx.shape[0]):
        flagged = dx[k] * dx[k] > fraction * bound or dy[k] * dy[k] > fraction * bound
        missed += dx[k] * dx[k] + dy[k] * dy[k] > bound and not flagged
    return missed


def test_no_sphere_past_its_bound_escapes_the_column_count():
    """settle_spheres counts columns above SUSPECT x a sphere's bound and checks the spheres
    exactly only then: every sphere past its bound must have such a column, in rounded
    arithmetic too. Seeded fuzz along the bound, densest on the diagonal (equal columns)."""
    rng = np.random.default_rng(0)
    bound = (0.5 * 1.2e-3) ** 2  # a half skin squared [m^2]
    angle = np.pi / 4 + rng.normal(0.0, 0.05, 1_000_000)
    r = np.sqrt(bound) * (1.0 + rng.uniform(-1e-15, 0.2, angle.size))
    dx, dy = r * np.cos(angle), r * np.sin(angle)
    assert _missed(dx, dy, bound, SUSPECT) == 0
    assert _missed(dx, dy, bound, 0.55) > 1000  # the fuzz reaches what a looser count misses
