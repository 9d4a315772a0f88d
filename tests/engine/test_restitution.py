# SPDX-License-Identifier: MIT
"""Contacts given by restitution (sawtooth_twin/restitution.py, scene keys): the clamped law's
e(gamma_n) from the scipy reference, its inversion, and the scene's checks. The round trip
through the engine's own collisions is in test_collisions.py."""
import math

import numpy as np
import pytest

from sawtooth_twin import Scene, SceneError
from sawtooth_twin.engine.contact_reference import hertz_collision
from sawtooth_twin.engine.restitution import (
    E_MAX,
    E_MIN,
    LARGE_X_COEFF,
    SMALL_X_SLOPE,
    X_BRACKET,
    damping_for_restitution,
    damping_scale,
    restitution_of,
)
from sawtooth_twin.engine.scene import Particles
from tests.support import MASS, RHO, TABLE_I, R, scene_dict

D = 2 * R
TWO = {"positions": [[0.0, 0.0], [0.1, 0.0]]}
CHANNEL = {"shape": "straight", "width": 0.05, "length": 0.1}


def law(**keys) -> dict:
    return {"k_n": TABLE_I["k_n"], **keys}


def test_e_falls_strictly_with_damping_and_reaches_zero_only_at_infinity():
    xs = np.geomspace(*X_BRACKET, 27)
    e = np.array([restitution_of(x) for x in xs])
    assert np.all(np.diff(e) < 0)  # monotone: the inversion has one root
    # the bounds the solver brackets with hold everywhere
    assert np.all(e > 1 - SMALL_X_SLOPE * xs) and np.all(e < LARGE_X_COEFF * xs ** (-5 / 3))
    assert e[0] > E_MAX and e[-1] < E_MIN  # the bracket covers the accepted range
    # strong damping: e ~ x^(-5/3), no positive floor despite the clamp
    assert e[-1] < 1e-9
    slope = np.polyfit(np.log(xs[-6:]), np.log(e[-6:]), 1)[0]
    assert slope == pytest.approx(-5 / 3, abs=1e-3)


def test_e_depends_on_the_dimensionless_damping_alone():
    """e at the same x = gamma_n / damping_scale for very different k_n, m_eff, d, v."""
    for x in (0.01, 0.7, 20.0):
        es = [hertz_collision(v, k_n=k, gamma_n=x * damping_scale(at_speed=v, k_n=k, m_eff=m,
                                                                   d=d), m_eff=m, d=d)[0]
              for k, m, d, v in ((1e4, MASS, D, 0.1), (1e9, 0.03, 0.02, 3.0),
                                 (10.0, 1e-4, 1e-3, 0.001))]
        assert max(es) - min(es) < 1e-10, (x, es)


@pytest.mark.parametrize("e", [E_MIN, 0.05, 0.5, 0.97, E_MAX])
def test_solved_damping_gives_the_restitution_at_the_scenes_parameters(e):
    for m_eff, v in ((MASS / 2, 0.02), (MASS, 0.7)):
        gamma = damping_for_restitution(e, at_speed=v, k_n=TABLE_I["k_n"], m_eff=m_eff, d=D)
        got, _ = hertz_collision(v, k_n=TABLE_I["k_n"], gamma_n=gamma, m_eff=m_eff, d=D)
        assert abs(got - e) < 1e-9 * max(e, 1e-3), (e, m_eff, v, got)


def test_scene_carries_the_solved_damping_and_what_the_user_gave():
    scene = Scene.from_dict(scene_dict(
        particles={"positions": [[0.0, 0.05]]}, channel=CHANNEL,
        contacts={"particle": law(restitution=0.9, at_speed=0.1),
                  "wall": law(restitution=0.65, at_speed=0.2)}))
    pc, wc = scene.particle_contacts, scene.wall_contacts
    assert (pc.restitution, pc.at_speed, wc.restitution, wc.at_speed) == (0.9, 0.1, 0.65, 0.2)
    assert pc.gamma_n == damping_for_restitution(0.9, at_speed=0.1, k_n=1e4, m_eff=MASS / 2,
                                                 d=D)
    assert wc.gamma_n == damping_for_restitution(0.65, at_speed=0.2, k_n=1e4, m_eff=MASS, d=D)
    assert "restitution=0.65" in repr(scene)  # a printed scene shows where gamma_n came from
    # heavier spheres: re-solved for the new mass (gamma_scale ~ m^(-3/5) at a fixed e)
    heavy = scene.with_changes(particles=Particles(radius=R, density=2 * RHO,
                                                   positions=np.array([[0.0, 0.05]])))
    assert heavy.wall_contacts.gamma_n == pytest.approx(wc.gamma_n * 2 ** -0.6, rel=1e-9)
    assert heavy.wall_contacts.restitution == 0.65


def test_restitution_keys_survive_the_yaml_a_recording_keeps():
    text = """
particles: {radius: 6.0e-3, density: 7870, positions: [[0, 0], [0.1, 0]]}
contacts:
  particle: {k_n: 1.0e4, restitution: 0.8, at_speed: 5.0e-2}
"""
    a = Scene.from_yaml_text(text)
    b = Scene.from_dict(scene_dict(particles=TWO,
                                   contacts={"particle": law(restitution=0.8, at_speed=0.05)}))
    assert a.particle_contacts == b.particle_contacts  # same solve, bit for bit
    assert a.particle_contacts.restitution == 0.8 and a.particle_contacts.at_speed == 0.05


def test_restitution_one_is_the_undamped_law_and_gamma_scenes_are_untouched():
    s = Scene.from_dict(scene_dict(particles=TWO,
                                   contacts={"particle": law(restitution=1, at_speed=0.1)}))
    assert s.particle_contacts.gamma_n == 0.0
    g = Scene.from_dict(scene_dict(particles=TWO, contacts={"particle": law(gamma_n=5e3)}))
    assert g.particle_contacts.gamma_n == 5e3 and g.particle_contacts.restitution is None


@pytest.mark.parametrize("kind", ["particle", "wall"])
@pytest.mark.parametrize("e", [1.2, 1.0 + 1e-12, 0.0, -0.3, 1e-9, 1 - 1e-9])
def test_unreachable_restitution_is_refused_with_the_range(kind, e):
    contacts = {kind: law(restitution=e, at_speed=0.1)}
    extra = {"channel": CHANNEL, "particles": {"positions": [[0.0, 0.05]]}} if kind == "wall" \
        else {"particles": TWO}
    with pytest.raises(SceneError) as err:
        Scene.from_dict(scene_dict(contacts=contacts, **extra))
    msg = str(err.value)
    assert f"contacts.{kind}.restitution = {e!r}" in msg
    assert "0 < e <= 1" in msg and f"allowed: {E_MIN:g} <= e <= 1 - 1e-06, or e = 1" in msg


@pytest.mark.parametrize("block,words", [
    (law(gamma_n=5e3, restitution=0.5, at_speed=0.1), ["either gamma_n", "not both"]),
    (law(gamma_n=5e3, restitution=0.5), ["either gamma_n", "not both"]),
    (law(restitution=0.5), ["restitution needs contacts.particle.at_speed"]),
    (law(at_speed=0.1), ["at_speed needs contacts.particle.restitution"]),
    (law(restitution=0.5, at_speed=0.0), ["contacts.particle.at_speed", "(0.0, 100.0] m/s"]),
    (law(restitution=0.5, at_speed=math.inf), ["contacts.particle.at_speed"]),
    (law(restitution="high", at_speed=0.1), ["contacts.particle.restitution must be a number"]),
    (law(e=0.5, at_speed=0.1), ["unknown key 'e'", "restitution"]),
])
def test_mixed_or_incomplete_restitution_keys_are_refused(block, words):
    with pytest.raises(SceneError) as err:
        Scene.from_dict(scene_dict(particles=TWO, contacts={"particle": block}))
    for w in words:
        assert w in str(err.value), (w, str(err.value))
