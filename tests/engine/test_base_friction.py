# SPDX-License-Identifier: MIT
"""Kondic base friction: rolling, sliding and stick-slip against closed forms and the scipy
reference of tests/reference.py."""
import math

import numpy as np
import pytest

from sawtooth_twin import Scene, Simulator
from tests.reference import kondic_sphere, slip_to_rolling
from tests.support import MASS, TABLE_I, R, scene_dict

G = 9.81
BASE = {"mu_s": TABLE_I["mu_s"], "mu_d": TABLE_I["mu_d"], "gravity": G}


def lone_sphere(drive=None, velocity=(0.0, 0.0), spin=(0.0, 0.0), method="gear5"):
    blocks = {"particles": {"positions": [[0.0, 0.0]], "velocities": [list(velocity)],
                            "spins": [list(spin)]},
              "base": BASE, "integrator": {"method": method}}
    if drive:
        blocks["drive"] = drive
    return Simulator(Scene.from_dict(scene_dict(**blocks)))


def record(sim, t_end, every):
    ts, xs, vs, ws = [], [], [], []
    while sim.time < t_end - 1e-12:
        sim.run(every)
        ts.append(sim.time)
        xs.append(sim.positions[0])
        vs.append(sim.velocities[0])
        ws.append(sim.spins[0])
    return np.array(ts), np.array(xs), np.array(vs), np.array(ws)


@pytest.mark.parametrize("method", ["gear5", "verlet"])
def test_rolling_sphere_moves_five_sevenths_of_the_plate(method):
    A, f = 0.0075, 5.0  # A w^2 = 7.4 m/s^2 < (7/2) mu_s g = 17.2 m/s^2: it rolls throughout
    omega = 2 * math.pi * f
    sim = lone_sphere(drive={"amplitude": A, "frequency": f}, method=method)
    t, x, v, w = record(sim, 0.6, 0.01)
    plate = -A * np.cos(omega * t)  # X(t), the container's displacement
    # container frame: x(t) = -(5/7) (X(t) - X(0))
    expected = -5.0 / 7.0 * (plate + A)
    assert np.max(np.abs(x[:, 0] - expected)) < 1e-6 * A
    assert np.allclose(x[:, 1], 0.0)
    # rolling: no slip at the contact point
    slip = v[:, 0] - R * w[:, 1]
    assert np.max(np.abs(slip)) < 1e-9
    assert sim.state.rolling.all()
    # rolling without slip from rest: the sphere has turned by x / R about y
    assert sim.spin_angles[0] == pytest.approx([0.0, sim.positions[0, 0] / R], abs=1e-9)


@pytest.mark.parametrize("method", ["gear5", "verlet"])
def test_sliding_sphere_rolls_at_five_sevenths_after_two_sevenths_of_energy(method):
    v0 = 0.4
    sim = lone_sphere(velocity=(v0, 0.0), method=method)
    assert not sim.state.rolling[0]
    t_roll = 2 * v0 / (7 * TABLE_I["mu_d"] * G)
    sim.run(t_roll - 5e-4)
    assert not sim.state.rolling[0]
    sim.run(1e-3)
    assert sim.state.rolling[0]
    ke0 = 0.5 * MASS * v0 ** 2
    sim.run(0.1)
    v = sim.velocities[0]
    # the snap conserves the angular momentum about the contact point exactly
    assert v[0] == pytest.approx(5.0 / 7.0 * v0, rel=1e-10)
    assert abs(v[1]) < 1e-12
    assert sim.spins[0, 1] * R == pytest.approx(v[0], rel=1e-9)
    assert sim.kinetic_energy() == pytest.approx(5.0 / 7.0 * ke0, rel=1e-10)
    # while rolling freely nothing changes any more
    x1 = sim.positions[0, 0]
    sim.run(0.1)
    assert sim.positions[0, 0] - x1 == pytest.approx(0.1 * 5.0 / 7.0 * v0, rel=1e-6)


@pytest.mark.parametrize("method", ["gear5", "verlet"])
def test_stick_slip_follows_event_located_reference(method):
    # A w^2 = 24 m/s^2 > 17.2 m/s^2: the sphere rolls while the plate's acceleration is
    # small and slides around its peaks, several switches per period.
    A, f = 0.0075, 9.0
    sim = lone_sphere(drive={"amplitude": A, "frequency": f}, method=method)
    t, x, v, w = record(sim, 0.5, 0.005)
    ref = kondic_sphere(0.5, v0=np.zeros(2), w0=np.zeros(2), radius=R, mass=MASS,
                        mu_s=TABLE_I["mu_s"], mu_d=TABLE_I["mu_d"], g=G, amplitude=A,
                        frequency=f, t_eval=t)
    assert np.allclose(ref["t"], t)
    v_scale = A * 2 * math.pi * f
    # the engine switches modes at step boundaries: errors of order dt / period
    assert np.max(np.abs(v[:, 0] - ref["v"][:, 0])) < 1e-4 * v_scale
    assert np.max(np.abs(w[:, 1] - ref["w"][:, 1])) * R < 1e-4 * v_scale
    assert np.max(np.abs(x[:, 0] - ref["x"][:, 0])) < 5e-4 * A


@pytest.mark.parametrize("method", ["gear5", "verlet"])
def test_slowly_decaying_slip_goes_back_to_rolling(method):
    """The drive nearly balances sliding friction ((2/7)|F_o| = 0.9 mu_d m g) and pulls the
    slip sideways: it decays slowly to zero and the sphere must roll from then on. Below
    (7/2) mu_d g dt / 0.16 of slip gear5 cannot follow the friction's direction (it swings
    it sideways every other step and the slip never reaches zero) unless the direction is
    held there (kernels/base.kondic_friction)."""
    f = 1.0
    A = 0.9 * 3.5 * TABLE_I["mu_d"] * G / (2 * math.pi * f) ** 2
    v0 = np.array([0.0, 0.01])
    t_ref, v_ref = slip_to_rolling(v0=v0, mu_d=TABLE_I["mu_d"], g=G, amplitude=A, frequency=f)
    sim = lone_sphere(drive={"amplitude": A, "frequency": f}, velocity=v0, method=method)
    dt = sim.dt
    while not sim.state.rolling[0] and sim.time < 2 * t_ref:
        sim.run_steps(1)
    assert sim.state.rolling[0], f"still sliding at {sim.time:.4g} s (reference: {t_ref:.4g} s)"
    assert abs(sim.time - t_ref) <= 2 * dt
    # rolling on for up to 2 dt, the velocity changes by (5/7) |F_o| / m per second
    assert np.max(np.abs(sim.velocities[0] - v_ref)) < 2 * dt * 5 / 7 * A * (2 * math.pi * f) ** 2


def test_fast_plate_makes_sphere_slide():
    """Far above the rolling limit the sphere slides: the friction saturates at mu_d m g."""
    A, f = 0.0075, 20.0
    sim = lone_sphere(drive={"amplitude": A, "frequency": f})
    t, x, v, w = record(sim, 0.3, 1e-4)
    slip = np.abs(v[:, 0] - R * w[:, 1])
    assert np.mean(slip > 1e-6) > 0.8
    # sliding sphere: |a - a_drive| = mu_d g at most
    acc = np.gradient(v[:, 0], t)
    a_drive = -A * (2 * math.pi * f) ** 2 * np.cos(2 * math.pi * f * t)
    assert np.percentile(np.abs(acc - a_drive), 90) <= TABLE_I["mu_d"] * G * 1.05
