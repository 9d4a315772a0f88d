# SPDX-License-Identifier: MIT
"""Scene files: YAML number traps, defaults, and a clear SceneError for every bad input."""
import math
from dataclasses import replace

import numpy as np
import pytest

from sawtooth_twin import Scene, SceneError, Simulator
from sawtooth_twin.engine.scene import MAX_CELLS, ContactLaw, Drive, Integrator
from sawtooth_twin.resources import load_yaml
from sawtooth_twin.studies.spec import apply_changes
from tests.reference import hertz_collision
from tests.support import ROOT, R, scene_dict

CONTACTS = {"particle": {"k_n": 1e4, "gamma_n": 5e3}, "wall": {"k_n": 1e4, "gamma_n": 1.3e4}}
CHANNEL = {"shape": "sawtooth", "cells": 2, "passage_width": 0.016, "depth": 0.0254}


def test_yaml_1_1_exponents_load_as_numbers(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("""
particles: {radius: 6.0e-3, density: 7.87e+3, positions: [[0, 0], [0.1, 0]]}
contacts:
  particle: {k_n: 1e+4, gamma_n: 5E3}
integrator: {method: verlet, dt: 1.0e-5}
""")
    scene = Scene.from_yaml(path)
    assert scene.particle_contacts.k_n == 1e4 and scene.particle_contacts.gamma_n == 5e3
    assert scene.particles.radius == 6e-3 and scene.particles.density == 7870.0
    assert scene.integrator.dt == 1e-5


def test_standard_scene_is_the_papers():
    scene = Scene.from_yaml(ROOT / "config/scenes/standard.yaml")
    p = scene.particles
    assert p.mass == pytest.approx(7.12e-3, rel=2e-3)
    # both of Table I's damping constants one decade lower (docs/reproduction, "Three
    # readings"): 5e3 -> 5e2 1/s between spheres, 1.3e4 -> 1.3e3 1/s at the wall, the wall
    # given by its restitution
    assert scene.particle_contacts.k_n == 1e4 and scene.particle_contacts.gamma_n == 5e2
    wall = scene.wall_contacts
    assert wall.k_n == 1e4 and (wall.restitution, wall.at_speed) == (0.65, 0.1)
    assert wall.gamma_n == pytest.approx(1.3e3, rel=0.01)
    # what they bounce like at 0.1 m/s (the scipy reference, not the engine): steel on steel
    # near 0.9, steel on the plexiglass wall 0.65, the spheres the more elastic
    e_pp = hertz_collision(0.1, k_n=1e4, gamma_n=5e2, m_eff=p.mass / 2, d=2 * R)[0]
    e_pw = hertz_collision(0.1, k_n=1e4, gamma_n=wall.gamma_n, m_eff=p.mass, d=2 * R)[0]
    assert e_pp == pytest.approx(0.89, abs=0.005) and e_pw == pytest.approx(0.65, abs=0.005)
    assert (scene.channel.passage_width, scene.channel.depth) == (0.016, 0.0254)
    assert scene.drive.amplitude == 0.0075 and scene.drive.frequency == 5.0
    assert scene.channel.beta == pytest.approx(math.radians(72))
    assert scene.integrator.method == "gear5" and scene.integrator.dt == 1e-5
    assert p.count == round(0.6 * 21 * 10)


def test_absent_blocks_are_none():
    scene = Scene.from_dict(scene_dict(particles={"positions": [[0, 0]]}))
    assert scene.base is None and scene.drive is None and scene.channel is None
    assert scene.particle_contacts is None and scene.wall_contacts is None


@pytest.mark.parametrize("blocks,words", [
    ({"colour": "red"}, ["colour", "allowed keys"]),
    ({"particles": {"radius": -0.006, "fill": 0.5}, "contacts": CONTACTS, "channel": CHANNEL},
     ["particles.radius", "[1e-06, 1.0] m"]),
    ({"particles": {"fill": 1.2}, "contacts": CONTACTS, "channel": CHANNEL},
     ["particles.fill", "(0.0, 1.0]"]),
    ({"particles": {"count": 10 ** 6}, "contacts": CONTACTS, "channel": CHANNEL},
     ["particles.count", "capacity"]),
    ({"particles": {"positions": [[0, 0], [0.005, 0]]}}, ["overlap", "0 and 1"]),
    ({"particles": {"fill": 0.5}, "contacts": CONTACTS,
      "channel": {**CHANNEL, "passage_width": 0.011}}, ["passage_width", "too narrow"]),
    ({"particles": {"fill": 0.5}, "contacts": CONTACTS,
      "channel": {"shape": "straight", "width": 0.01, "length": 0.1}}, ["width", "too narrow"]),
    ({"particles": {"fill": 0.5}, "contacts": CONTACTS, "channel": {**CHANNEL, "shape": "round"}},
     ["channel.shape", "sawtooth"]),
    ({"particles": {"positions": [[0, 0]]}, "integrator": {"method": "rk4"}},
     ["integrator.method", "gear5"]),
    ({"particles": {"positions": [[0, 0]]}, "integrator": {"dt": 0.0}}, ["integrator.dt"]),
    ({"particles": {"positions": [[0, 0]]}, "base": {"mu_s": 0.3, "mu_d": 0.5}}, ["mu_d"]),
    ({"particles": {"positions": [[0, 0]]}, "drive": {"amplitude": "big", "frequency": 5}},
     ["drive.amplitude"]),
    ({"particles": {"positions": [[0, 0]]}, "drive": {"amplitude": float("nan"),
                                                      "frequency": 5}}, ["drive.amplitude"]),
    ({"particles": {"fill": 0.5}}, ["fill", "channel"]),
    ({"particles": {"fill": 0.5}, "channel": CHANNEL}, ["contacts.wall"]),
    ({"particles": {"fill": 0.5, "count": 4}, "contacts": CONTACTS, "channel": CHANNEL},
     ["exactly one"]),
    ({"particles": {"positions": [[0.009, 0.0]]}, "contacts": CONTACTS, "channel": CHANNEL},
     ["positions[0]", "wall"]),
    ({"particles": {"positions": [[0, 0]], "velocities": [[0, 0], [1, 1]]}},
     ["velocities", "2 rows"]),
    ({"particles": {"positions": [[0, 0]]}, "channel": {**CHANNEL, "alpha_deg": 80.0}},
     ["alpha_deg"]),
    ({"particles": {"positions": [[0, 0]], "initial_speed": -0.1}}, ["initial_speed"]),
    ({"particles": {"positions": [[0, 0]], "initial_speed": 0.1, "velocities": [[1, 0]]}},
     ["initial_speed", "not both"]),
])
def test_bad_input_names_key_and_range(blocks, words):
    with pytest.raises(SceneError) as err:
        Scene.from_dict(scene_dict(**blocks))
    for word in words:
        assert word in str(err.value)


STANDARD = ROOT / "config" / "scenes" / "standard.yaml"


def standard_with(**changes) -> dict:
    """The standard scene as a dict, with dotted keys set (None deletes)."""
    return apply_changes(load_yaml(STANDARD.read_text(), source="standard"), changes)


# What issue 11 found, and the other engine limits: each refused naming the key and the bound.
@pytest.mark.parametrize("changes,words", [
    ({"channel.depth": 1e308}, ["channel.depth = 1e+308", "(0.0, 10.0] m"]),
    ({"channel.passage_width": 1e30}, ["channel.passage_width = 1e+30", "(0.0, 10.0] m"]),
    ({"channel.cells": 10 ** 30}, ["channel.cells", "[1, 1000]"]),
    ({"channel.passage_width": 2.5}, ["passage_width 2.5 m", "1746 sphere areas",
                                      "at most 60"]),
    ({"contacts.particle.k_n": 1e308}, ["contacts.particle.k_n", "(0.0, 1e+12] N/m"]),
    ({"contacts.particle.gamma_n": 1e9}, ["contacts.particle.gamma_n", "[0.0, 1e+08] 1/s"]),
    ({"contacts.wall.at_speed": 1e3}, ["contacts.wall.at_speed", "(0.0, 100.0] m/s"]),
    ({"particles.density": 1e308}, ["particles.density", "[1.0, 100000.0] kg/m^3"]),
    ({"particles.radius": 1e-7}, ["particles.radius", "[1e-06, 1.0] m"]),
    ({"particles.initial_speed": 1e3}, ["particles.initial_speed", "[0.0, 100.0] m/s"]),
    ({"base.gravity": 1e30}, ["base.gravity", "(0.0, 1000.0] m/s^2"]),
    ({"base.mu_s": 1e30}, ["base.mu_s", "[0.0, 10.0]"]),
    ({"drive.amplitude": 2.0}, ["drive.amplitude", "[0.0, 1.0] m"]),
    ({"drive.frequency": 1e3}, ["drive.frequency", "[0.0, 100.0] Hz"]),
    ({"integrator.dt": 1e-12}, ["integrator.dt", "[1e-09, 0.01] s"]),
    ({"integrator.dt": 1e-3, "drive.frequency": 50.0},
     ["drive.frequency = 50 Hz at integrator.dt = 0.001 s", "frequency x dt <= 1/50"]),
    ({"channel": {"shape": "straight", "width": 0.05, "length": 10.0}},
     ["channel.length = 10 m", "at most 1000 radii"]),
    ({"channel": {"shape": "straight", "width": 1.0, "length": 0.5}},
     ["straight cell of width 1 m", "at most 2000"]),
    ({"channel": {"shape": "straight", "width": 0.03, "length": 5.0, "cells": 1000}},
     ["corridor", "at most 200000 radii"]),
    ({"channel": {"shape": "straight", "width": 0.5, "length": 0.1, "cells": 1000},
      "particles.fill": 1.0}, ["particles.fill asks for", "at most 100000"]),
    ({"particles.fill": None, "particles.positions": [[0.0, 0.05]] * 100_001},
     ["particles.positions has 100001 rows", "1..100000"]),
    ({"particles.fill": None, "particles.positions": [[0.0, 0.05]],
      "particles.velocities": [[150.0, 0.0]]}, ["particles.velocities[0]", "at most 100 m/s"]),
    ({"particles.fill": None, "particles.positions": [[0.0, 0.05]],
      "particles.spins": [[0.0, 2e4]]}, ["particles.spins[0]", "rim speed of 120 m/s"]),
    ({"channel": None, "contacts.wall": None, "particles.fill": None,
      "particles.positions": [[0.0, 0.0], [1e4, 0.0]]},
     ["particles.positions[1]", "|x|, |y| <= 1000 m"]),
])
def test_engine_limits_are_refused_naming_key_and_bound(changes, words):
    with pytest.raises(SceneError) as err:
        Scene.from_dict(standard_with(**changes))
    for word in words:
        assert word in str(err.value), str(err.value)


def test_with_changes_checks_the_same_bounds():
    """Dataclasses given to with_changes (the twin's drive commands, cli overrides) meet the
    same bounds as parsed values."""
    scene = Scene.from_yaml(STANDARD)
    for block, words in ((dict(drive=Drive(amplitude=1e30, frequency=5.0)), "drive.amplitude"),
                         (dict(drive=Drive(amplitude=0.005, frequency=math.nan)),
                          "drive.frequency = nan"),
                         (dict(wall_contacts=ContactLaw(k_n=1e308, gamma_n=0.0)),
                          "contacts.wall.k_n"),
                         (dict(integrator=Integrator(method="gear5", dt=0.01)),
                          "frequency x dt"),
                         (dict(channel=replace(scene.channel, alpha=scene.channel.beta + 0.1)),
                          "channel.alpha_deg"),
                         (dict(channel=replace(scene.channel, beta=math.radians(90.0))),
                          "channel.beta_deg"),
                         (dict(channel=replace(scene.channel, shift=1.5)), "channel.shift")):
        with pytest.raises(SceneError, match=words.replace(".", r"\.")):
            scene.with_changes(**block)
    sim = Simulator(scene)
    with pytest.raises(SceneError, match=r"drive\.frequency = 1000\.0 .* \[0\.0, 100\.0\] Hz"):
        sim.set_drive(0.005, 1000.0)
    assert sim.drive == scene.drive  # refused: nothing changed


def test_the_largest_corridor_builds_quickly_enough_to_run():
    """MAX_CELLS standard cells: the wall lookup is built in O(items); the kernel runs."""
    scene = Scene.from_dict(standard_with(**{"channel.cells": MAX_CELLS, "particles.fill": 0.05}))
    sim = Simulator(scene)
    sim.run_steps(5)
    assert scene.particles.count == round(0.05 * 21 * MAX_CELLS)
    assert np.all(np.isfinite(sim.positions))


def test_fill_places_up_to_full_packing():
    scene = Scene.from_dict(scene_dict(particles={"fill": 1.0}, contacts=CONTACTS,
                                       channel=CHANNEL))
    sim = Simulator(scene)
    assert scene.particles.count == sim.geometry.capacity
    pos = sim.positions
    d = pos[:, None] - pos[None]
    d[..., 1] -= sim.geometry.period * np.round(d[..., 1] / sim.geometry.period)
    r = np.sqrt((d ** 2).sum(-1)) + np.eye(len(pos))
    assert r.min() >= 2 * R * (1 - 1e-9)
    assert sim.geometry.clearance(pos).min() >= R * (1 - 1e-9)


def test_missing_file_is_a_scene_error(tmp_path):
    with pytest.raises(SceneError, match="cannot read"):
        Scene.from_yaml(tmp_path / "nope.yaml")


def test_initial_speed_starts_every_sphere_rolling_in_a_seeded_direction():
    blocks = dict(particles={"fill": 0.5}, contacts=CONTACTS, channel=CHANNEL,
                  base={"mu_s": 0.5, "mu_d": 0.4})
    at_rest = Simulator(Scene.from_dict(scene_dict(**blocks)))
    blocks["particles"] = {"fill": 0.5, "initial_speed": 0.05}
    moving = Simulator(Scene.from_dict(scene_dict(**blocks)))
    # the same places and tracers as without it: the directions are drawn last
    np.testing.assert_array_equal(moving.positions, at_rest.positions)
    np.testing.assert_array_equal(moving.tracers, at_rest.tracers)
    v, w = moving.velocities, moving.spins
    np.testing.assert_allclose(np.hypot(v[:, 0], v[:, 1]), 0.05, rtol=1e-12)
    # rolling: the contact point v + R w x (-z) = (v_x - R w_y, v_y + R w_x) is at rest
    np.testing.assert_allclose(v[:, 0] - R * w[:, 1], 0.0, atol=1e-15)
    np.testing.assert_allclose(v[:, 1] + R * w[:, 0], 0.0, atol=1e-15)
    angles = np.arctan2(v[:, 1], v[:, 0])
    assert np.ptp(angles) > 3.0  # spread over the circle, not one direction
    blocks["seed"] = 1
    other = Simulator(Scene.from_dict(scene_dict(**blocks)))
    assert not np.allclose(other.velocities, v)
