# SPDX-License-Identifier: MIT
"""Refusal of unresolvable scenes, and the run-time guards: never a silent NaN."""
import math

import numpy as np
import pytest

from sawtooth_twin import Scene, SceneError, SimulationUnstable, Simulator
from sawtooth_twin.engine.limits import MAX_OVERLAP_FRACTION, max_stable_dt
from tests.support import scene_dict

TWO = {"positions": [[-0.007, 0.0], [0.007, 0.0]], "velocities": [[0.5, 0.0], [-0.5, 0.0]]}


def steel(k_n, dt, method="gear5"):
    return Scene.from_dict(scene_dict(particles=TWO,
                                      contacts={"particle": {"k_n": k_n, "gamma_n": 5e3}},
                                      integrator={"method": method, "dt": dt}))


@pytest.mark.parametrize("method", ["gear5", "verlet"])
def test_real_steel_at_paper_dt_is_refused_naming_largest_dt(method):
    scene = steel(1e9, 1e-5, method)
    with pytest.raises(SimulationUnstable) as err:
        Simulator(scene)
    msg = str(err.value)
    assert "integrator.dt" in msg and "largest dt" in msg
    assert err.value.max_dt == pytest.approx(max_stable_dt(scene))
    assert f"{err.value.max_dt:.3g}" in msg
    assert err.value.max_dt < 1e-5


def test_refused_scene_runs_at_the_dt_it_names():
    dt = max_stable_dt(steel(1e9, 1e-5))
    sim = Simulator(steel(1e9, dt))
    sim.run(0.004)
    v = sim.velocities
    assert np.all(np.isfinite(v)) and v[0, 0] < 0 < v[1, 0]  # bounced apart


def test_verlet_accepts_larger_steps_than_gear():
    assert max_stable_dt(steel(1e9, 1e-6, "verlet")) > max_stable_dt(steel(1e9, 1e-6, "gear5"))


def test_contacts_too_soft_for_the_drive_are_refused():
    scene = Scene.from_dict(scene_dict(
        particles={"fill": 0.3},
        contacts={"particle": {"k_n": 1e4, "gamma_n": 5e3}, "wall": {"k_n": 1e4, "gamma_n": 1e4}},
        drive={"amplitude": 0.03, "frequency": 30.0},
        channel={"shape": "sawtooth", "cells": 2, "passage_width": 0.016, "depth": 0.0254}))
    with pytest.raises(SimulationUnstable, match="too soft"):
        Simulator(scene)


def gas():
    return Simulator(Scene.from_dict(scene_dict(
        particles={"positions": [[0.0, 0.0], [0.03, 0.0], [0.0, 0.03]]},
        contacts={"particle": {"k_n": 1e4, "gamma_n": 5e3}})))


def test_nan_is_caught_with_time_and_particle_and_state_kept():
    sim = gas()
    sim.run(0.01)
    before = sim.positions
    sim.state.trans[3, 2, 0] = np.nan  # corrupt one sphere's third derivative
    with pytest.raises(SimulationUnstable) as err:
        sim.run(0.01)
    assert err.value.particle == 2 and err.value.time == pytest.approx(0.01 + 1e-5)
    assert "NaN" in str(err.value)
    assert np.all(np.isfinite(sim.positions)) and np.array_equal(sim.positions[:2], before[:2])
    # nothing observed after the restored state survives
    assert sim.samples[-1, 0] == pytest.approx(sim.time) and np.all(np.isfinite(sim.samples))


def test_runaway_energy_is_caught():
    sim = gas()
    sim.state.trans[1, 1, 1] = 500.0 * sim.dt  # 500 m/s
    with pytest.raises(SimulationUnstable, match="runaway") as err:
        sim.run(0.001)
    assert err.value.particle == 1


def test_deep_overlap_is_caught():
    sim = gas()
    sim.state.trans[0, 1] = [0.0, 0.012 * (1 - 1.5 * MAX_OVERLAP_FRACTION)]
    sim.state.trans[0, 2] = [0.1, 0.1]
    sim.neighbours.stale[0] = True
    with pytest.raises(SimulationUnstable, match="overlap") as err:
        sim.run(0.001)
    assert err.value.particle in (0, 1)
    assert "% of the diameter" in str(err.value)


@pytest.mark.parametrize("amplitude,frequency", [(float("nan"), 5.0), (0.01, float("inf")),
                                                  (-0.01, 5.0), ("x", 5.0), (0.01, -1.0)])
def test_bad_drive_commands_are_refused_and_change_nothing(amplitude, frequency):
    sim = Simulator(Scene.from_dict(scene_dict(
        particles={"positions": [[0.0, 0.0]]}, base={"mu_s": 0.5, "mu_d": 0.4},
        drive={"amplitude": 0.0075, "frequency": 5.0})))
    sim.run(0.01)
    phase = sim.drive_phase()
    with pytest.raises(SceneError, match="drive"):
        sim.set_drive(amplitude, frequency)
    assert sim.drive.amplitude == 0.0075 and sim.drive.frequency == 5.0
    assert sim.drive_phase() == phase


def test_drive_change_keeps_phase_continuous():
    sim = Simulator(Scene.from_dict(scene_dict(
        particles={"positions": [[0.0, 0.0]]}, base={"mu_s": 0.5, "mu_d": 0.4},
        drive={"amplitude": 0.0075, "frequency": 5.0})))
    sim.run(0.0123)
    before = sim.drive_phase()
    sim.set_drive(0.005, 7.0)
    assert math.cos(sim.drive_phase()) == pytest.approx(math.cos(before), abs=1e-12)
    sim.run(0.01)
    assert sim.drive_phase() == pytest.approx(math.fmod(before, 2 * math.pi)
                                              + 2 * math.pi * 7.0 * 0.01, abs=1e-9)


def test_run_refuses_bad_durations():
    sim = gas()
    for bad in (float("nan"), -1.0, float("inf")):
        with pytest.raises(SceneError, match="seconds"):
            sim.run(bad)
