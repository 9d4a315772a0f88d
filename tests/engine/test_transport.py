# SPDX-License-Identifier: MIT
"""The ratchet works: the standard scene drifts towards -y, as in the paper (Fig. 1b)."""
import dataclasses

import pytest

from sawtooth_twin import Scene, Simulator
from tests.support import ROOT


@pytest.mark.slow
def test_standard_scene_drifts_towards_minus_y():
    scene = Scene.from_yaml(ROOT / "config/scenes/standard.yaml")
    scene = scene.with_changes(channel=dataclasses.replace(scene.channel, cells=4))
    sim = Simulator(scene)
    sim.run(8.0)
    drift = sim.drift_velocity(since=2.0)
    assert drift.mean < -3 * drift.stderr  # significantly negative


@pytest.mark.slow
def test_symmetric_teeth_do_not_drift():
    """alpha = beta: symmetric triangles, no ratchet (the paper's Fig. 4 limit)."""
    scene = Scene.from_yaml(ROOT / "config/scenes/standard.yaml")
    channel = dataclasses.replace(scene.channel, cells=4, alpha=scene.channel.beta)
    sim = Simulator(scene.with_changes(channel=channel))
    sim.run(8.0)
    drift = sim.drift_velocity(since=2.0)
    assert abs(drift.mean) < 3 * drift.stderr + 1e-4
