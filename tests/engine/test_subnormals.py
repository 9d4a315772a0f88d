# SPDX-License-Identifier: MIT
"""No subnormal numbers in the engine's state: where an axis has no force, Gear's corrector
shrinks the higher derivatives geometrically, and subnormal arithmetic costs about a hundred
times more on some CPUs (Intel). The step kernel runs with FTZ/DAZ set (kernels.fpenv)."""
import dataclasses

import numpy as np
import pytest

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.engine.state import subnormal_count
from sawtooth_twin.resources import find_scene


def standard(method: str, **changes) -> Scene:
    scene = Scene.from_yaml(find_scene("standard"))
    return scene.with_changes(
        integrator=dataclasses.replace(scene.integrator, method=method), **changes)


def subnormals(sim: Simulator) -> dict[str, int]:
    counts = sim.state.subnormal_counts()
    counts["neighbours.ref_positions"] = subnormal_count(sim.neighbours.ref_positions)
    for name in ("velocities", "spins", "spin_angles"):
        counts[name] = subnormal_count(getattr(sim, name))
    return {k: v for k, v in counts.items() if v}


@pytest.mark.slow
@pytest.mark.parametrize("method", ["gear5", "verlet"])
def test_standard_scene_keeps_no_subnormal_numbers(method):
    sim = Simulator(standard(method))
    for _ in range(3):
        sim.run(1.0)
        assert subnormals(sim) == {}, f"at t = {sim.time:.1f} s"


@pytest.mark.slow
@pytest.mark.parametrize("method", ["gear5", "verlet"])
def test_spheres_coming_to_rest_keep_no_subnormal_numbers(method):
    """Without a drive, spheres launched at 5 cm/s slide, roll and stop against the walls and
    each other: their forces vanish and the derivative stacks decay."""
    scene = standard(method, drive=None)
    scene = scene.with_changes(particles=dataclasses.replace(scene.particles,
                                                            initial_speed=0.05))
    sim = Simulator(scene)
    for _ in range(3):
        sim.run(1.0)
        assert subnormals(sim) == {}, f"at t = {sim.time:.1f} s"
    # the scene does what its name says: most spheres are (nearly) at rest
    assert np.median(np.hypot(*sim.velocities.T)) < 0.05


def test_subnormal_count_sees_subnormals():
    a = np.array([0.0, 1.0, 5e-324, -1e-310, np.finfo(float).tiny, np.nan])
    assert subnormal_count(a) == 2
