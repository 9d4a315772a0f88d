# SPDX-License-Identifier: MIT
"""Single collisions against the scipy reference (tests/reference.py) and closed forms, and
the face each side-wall contact is labelled with."""
import math

import numpy as np
import pytest

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.resources import load_yaml
from tests.reference import (
    hertz_collision,
    ramirez_restitution_first_order,
    undamped_hertz_duration,
)
from tests.support import MASS, ROOT, TABLE_I, R, scene_dict

SPEEDS = (0.05, 0.2, 0.5, 1.0)
D = 2 * R


def sphere_sphere(v: float, gamma_n: float | None, method: str = "gear5", dt: float = 1e-5,
                  law: dict | None = None):
    """Two spheres meeting head-on at relative speed v; returns (e, contact duration).
    ``law``: the contacts.particle block instead of Table I's k_n with ``gamma_n``."""
    gap = 1e-4
    scene = Scene.from_dict(scene_dict(
        particles={"positions": [[-R - gap, 0.0], [R + gap, 0.0]],
                   "velocities": [[v / 2, 0.0], [-v / 2, 0.0]]},
        contacts={"particle": law or {"k_n": TABLE_I["k_n"], "gamma_n": gamma_n}},
        integrator={"method": method, "dt": dt}))
    sim = Simulator(scene)
    sim.run(2 * gap / v + 4 * undamped_hertz_duration(v, k_n=TABLE_I["k_n"], m_eff=MASS / 2, d=D))
    (duration,) = sim.contact_durations()
    vel = sim.velocities
    return (vel[1, 0] - vel[0, 0]) / v, duration


def sphere_wall(v: float, gamma_n: float | None, method: str = "gear5", dt: float = 1e-5,
                law: dict | None = None):
    """A sphere hitting the flat right wall of a straight channel head-on (``law``: the
    contacts.wall block instead of Table I's k_nw with ``gamma_n``)."""
    width, gap = 0.05, 1e-4
    scene = Scene.from_dict(scene_dict(
        particles={"positions": [[width / 2 - R - gap, 0.05]], "velocities": [[v, 0.0]]},
        contacts={"wall": law or {"k_n": TABLE_I["k_nw"], "gamma_n": gamma_n}},
        channel={"shape": "straight", "width": width, "length": 0.1},
        integrator={"method": method, "dt": dt}))
    sim = Simulator(scene)
    sim.run(gap / v + 4 * undamped_hertz_duration(v, k_n=TABLE_I["k_nw"], m_eff=MASS, d=D))
    (duration,) = sim.wall_contact_durations()
    return -sim.velocities[0, 0] / v, duration


@pytest.mark.parametrize("v", SPEEDS)
@pytest.mark.parametrize("method", ["gear5", "verlet"])
def test_sphere_sphere_matches_reference(v, method):
    e_ref, t_ref = hertz_collision(v, k_n=TABLE_I["k_n"], gamma_n=TABLE_I["gamma_n"],
                                   m_eff=MASS / 2, d=D)
    e, t_c = sphere_sphere(v, TABLE_I["gamma_n"], method)
    assert 0.0 < e < 1.0
    assert abs(e - e_ref) < 1e-4  # of the approach speed
    assert abs(t_c - t_ref) <= 2e-5  # the engine counts whole steps


@pytest.mark.parametrize("v", SPEEDS)
@pytest.mark.parametrize("method", ["gear5", "verlet"])
def test_sphere_wall_matches_reference(v, method):
    e_ref, t_ref = hertz_collision(v, k_n=TABLE_I["k_nw"], gamma_n=TABLE_I["gamma_nw"],
                                   m_eff=MASS, d=D)
    e, t_c = sphere_wall(v, TABLE_I["gamma_nw"], method)
    assert 0.0 < e < 1.0
    assert abs(e - e_ref) < 1e-4  # of the approach speed
    assert abs(t_c - t_ref) <= 2e-5


@pytest.mark.parametrize("v", SPEEDS)
def test_undamped_collision_is_elastic_with_hertz_duration(v):
    e, t_c = sphere_sphere(v, 0.0)
    assert e == pytest.approx(1.0, abs=1e-6)
    t_hertz = undamped_hertz_duration(v, k_n=TABLE_I["k_n"], m_eff=MASS / 2, d=D)
    assert abs(t_c - t_hertz) <= 2e-5


def test_weak_damping_follows_ramirez_series():
    # x ~ 0.01: the series' second-order term is ~1e-4
    v = 0.3
    gamma = 40.0
    e_series, x = ramirez_restitution_first_order(v, k_n=TABLE_I["k_n"], gamma_n=gamma,
                                                  m_eff=MASS / 2, d=D)
    assert x < 0.02
    e, _ = sphere_sphere(v, gamma)
    # residual = C2 x^2 with C2 ~ 0.8 (Ramirez et al. give 0.798); a sign error in the damping
    # term would miss by 2 C1 x
    assert abs(e - e_series) < 2 * x * x


def test_restitution_error_shrinks_with_dt():
    """The engine converges to the reference: a 4x smaller step gives a smaller error."""
    v = 0.5
    e_ref, _ = hertz_collision(v, k_n=TABLE_I["k_n"], gamma_n=TABLE_I["gamma_n"],
                               m_eff=MASS / 2, d=D)
    for method in ("gear5", "verlet"):
        coarse = abs(sphere_sphere(v, TABLE_I["gamma_n"], method, dt=2e-5)[0] - e_ref)
        fine = abs(sphere_sphere(v, TABLE_I["gamma_n"], method, dt=5e-6)[0] - e_ref)
        assert fine < coarse, method


def test_restitution_falls_with_speed_like_viscoelastic_spheres():
    """Viscoelastic spheres: e decreases with impact speed (Ramirez et al.)."""
    es = [sphere_sphere(v, TABLE_I["gamma_n"])[0] for v in SPEEDS]
    assert np.all(np.diff(es) < 0)


@pytest.mark.parametrize("method", ["gear5", "verlet"])
@pytest.mark.parametrize("kind,e,v", [("sphere-sphere", 0.9, 0.1), ("sphere-sphere", 0.3, 0.4),
                                      ("sphere-wall", 0.65, 0.1), ("sphere-wall", 0.15, 0.02)])
def test_restitution_given_is_what_the_engine_collides_with(kind, e, v, method):
    """e given at a speed -> gamma_n solved by the scipy reference -> the engine's own head-on
    collision at that speed has that e (within 1 %), and gamma_n is what the Scene carries."""
    law = {"k_n": TABLE_I["k_n"], "restitution": e, "at_speed": v}
    collide = sphere_sphere if kind == "sphere-sphere" else sphere_wall
    measured, _ = collide(v, None, method, law=law)
    assert abs(measured - e) < 0.01 * e, (measured, e)
    # the same collision at another speed has another e: the law, not a fixed e, was set
    other, _ = collide(4 * v, None, method, law=law)
    assert other < measured - 0.02


def test_a_wall_contact_ends_when_a_set_state_takes_the_sphere_off_every_wall():
    # A sphere in wall contact that set_state moves off every wall (it has no listed wall item
    # after the rebuild) ends its contact in the log at that step, not never.
    v, width, gap = 0.2, 0.05, 1e-4
    scene = Scene.from_dict(scene_dict(
        particles={"positions": [[width / 2 - R - gap, 0.05]], "velocities": [[v, 0.0]]},
        contacts={"wall": {"k_n": TABLE_I["k_nw"], "gamma_n": TABLE_I["gamma_nw"]}},
        channel={"shape": "straight", "width": width, "length": 0.1}))
    sim = Simulator(scene)
    sim.run(gap / v + 0.3 * undamped_hertz_duration(v, k_n=TABLE_I["k_nw"], m_eff=MASS, d=D))
    state = sim.state.copy()
    began = int(state.wall_since[0])
    assert began >= 0 and len(sim.wall_events) == 0  # in contact
    state.trans[0, 0] = [0.0, 0.05]  # on the axis, 2 R + 0.026 m from both walls
    taken_off = sim.step_count
    sim.set_state(state)
    sim.run(1e-3)
    (event,) = sim.wall_events
    assert event[:3].tolist() == [0, began, taken_off]


# ----------------------------------------------------------------------------- wall faces

STANDARD = load_yaml((ROOT / "config" / "scenes" / "standard.yaml").read_text(),
                     source="standard")
W, H = STANDARD["channel"]["passage_width"], STANDARD["channel"]["depth"]
L = H * math.tan(math.radians(STANDARD["channel"]["beta_deg"]))  # alpha = 0 in the standard
BETA = math.radians(STANDARD["channel"]["beta_deg"])


def face_collision(start, direction, v: float = 0.1, method: str = "gear5"):
    """One sphere in the standard channel (no plate, no drive) sent from ``start`` [m] at v
    along ``direction``: (faces, gamma [deg]) of its wall contacts."""
    u = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    scene = Scene.from_dict(scene_dict(
        particles={"positions": [list(start)], "velocities": [list(v * u)]},
        contacts={"wall": {"k_n": TABLE_I["k_nw"], "gamma_n": TABLE_I["gamma_nw"]}},
        channel=STANDARD["channel"], integrator={"method": method, "dt": 1e-5}))
    sim = Simulator(scene)
    sim.run(0.05)  # 1e-4 m to go, then a contact of ~15 ms
    gamma, faces = sim.post_collision_angles(by_face=True)
    assert np.array_equal(gamma, sim.post_collision_angles())  # the plain call is unchanged
    return list(faces), gamma


GAP = 1e-4
# Right wall, cell 0, walking along +y: tip (w/2, 0), short face out to the corner (w/2 + h, 0),
# long face back to the next tip (w/2, L); its inward normal is -(sin beta, cos beta).
LONG_NORMAL = np.array([math.sin(BETA), math.cos(BETA)])
LONG_MID = np.array([W / 2 + H / 2, L / 2])
BISECTOR = np.array([-1 - math.cos(BETA), math.sin(BETA)])  # out of the corner (72 deg there)
BISECTOR /= np.linalg.norm(BISECTOR)
CORNER_START = np.array([W / 2 + H, 0.0]) + (R + GAP) / math.sin(BETA / 2) * BISECTOR


@pytest.mark.parametrize("name,start,direction,face", [
    ("short face, head-on", (W / 2 + H / 2, R + GAP), (0.0, -1.0), "short"),
    ("short face, oblique", (W / 2 + H / 2, R + GAP), (0.5, -1.0), "short"),
    ("long face, head-on", LONG_MID - (R + GAP) * LONG_NORMAL, LONG_NORMAL, "long"),
    ("long face of the left wall", LONG_MID * [-1, 1] - (R + GAP) * LONG_NORMAL * [-1, 1],
     LONG_NORMAL * [-1, 1], "long"),
    ("tooth tip, from the axis", (W / 2 - R - GAP, 0.0), (1.0, 0.0), "tip"),
    ("corner, along its bisector", CORNER_START, -BISECTOR, "corner"),
])
def test_each_wall_contact_is_labelled_with_its_face(name, start, direction, face):
    faces, gamma = face_collision(start, direction)
    assert faces == [face], name  # exactly one contact, on that face
    if face == "short":  # a short face (alpha = 0) sends the sphere up the channel: +y
        assert gamma[0] < 90
    if face == "tip":  # thrown back towards the axis: across the channel
        assert gamma[0] == pytest.approx(90.0, abs=1e-6)


def test_straight_walls_are_flat_and_verlet_labels_alike():
    faces, _ = face_collision(LONG_MID - (R + GAP) * LONG_NORMAL, LONG_NORMAL, method="verlet")
    assert faces == ["long"]
    width = 0.05
    scene = Scene.from_dict(scene_dict(
        particles={"positions": [[width / 2 - R - GAP, 0.05]], "velocities": [[0.1, 0.0]]},
        contacts={"wall": {"k_n": TABLE_I["k_nw"], "gamma_n": TABLE_I["gamma_nw"]}},
        channel={"shape": "straight", "width": width, "length": 0.1}))
    sim = Simulator(scene)
    sim.run(0.05)
    assert list(sim.post_collision_angles(by_face=True)[1]) == ["flat"]
