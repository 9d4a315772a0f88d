# SPDX-License-Identifier: MIT
"""Undamped dynamics conserves energy; forces are minus the gradient of the energy."""
import math

import numpy as np
import pytest

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.engine.channels import SawtoothChannel
from sawtooth_twin.engine.geometry import channel_geometry
from sawtooth_twin.engine.kernels.contact import hertz_energy, hertz_force
from tests.support import MASS, TABLE_I, R, scene_dict

D = 2 * R
K = TABLE_I["k_n"]


def elastic_energy(pos: np.ndarray, period: float | None, walls) -> float:
    """Brute-force Hertz energy (2/5) k/sqrt(d) delta^(5/2) of all pairs and wall contacts,
    written independently of the engine's kernels: every pair, every segment, every vertex,
    with the rule that a vertex counts only where the centre projects outside both of its
    segments."""
    u = 0.0
    rho = K / math.sqrt(D)
    diff = pos[:, None, :] - pos[None, :, :]
    if period:
        diff[..., 1] -= period * np.round(diff[..., 1] / period)
    r = np.sqrt(np.einsum("ijk,ijk->ij", diff, diff))
    iu = np.triu_indices(len(pos), 1)
    delta = np.clip(D - r[iu], 0.0, None)
    u += np.sum(0.4 * rho * delta ** 2.5)
    if walls is not None:
        a, e, length = walls.seg_a, walls.seg_e, walls.seg_len
        rel = pos[:, None, :] - a[None]
        t = np.einsum("nmk,mk->nm", rel, e)
        inside = (t > 0) & (t < length[None])
        dist = np.linalg.norm(rel - t[..., None] * e[None], axis=-1)
        u += np.sum(np.where(inside, 0.4 * rho * np.clip(R - dist, 0, None) ** 2.5, 0.0))
        arr = walls.arrays
        rel = pos[:, None, :] - arr.vert_p[None]
        outside = ((np.einsum("nvk,vk->nv", rel, arr.vert_e1) <= 0)
                   & (np.einsum("nvk,vk->nv", rel, arr.vert_e2) <= 0))
        dist = np.linalg.norm(rel, axis=-1)
        u += np.sum(np.where(outside, 0.4 * rho * np.clip(R - dist, 0, None) ** 2.5, 0.0))
    return float(u)


def total_energy(sim: Simulator) -> float:
    geom = sim.geometry
    return sim.kinetic_energy() + elastic_energy(
        sim.positions, geom.period if geom else None, geom.walls if geom else None)


def energy_drift(sim: Simulator, samples: int, every: float) -> float:
    """Largest relative deviation of the total energy from its start over ``samples`` runs
    of ``every`` seconds."""
    e0 = total_energy(sim)
    energies = []
    for _ in range(samples):
        sim.run(every)
        energies.append(total_energy(sim))
    return float(np.max(np.abs(np.array(energies) - e0)) / e0)


def test_contact_force_is_minus_energy_gradient(rng):
    for delta in rng.uniform(1e-6, 2e-3, 20):
        h = 1e-9
        numeric = (hertz_energy(delta + h, K, 1 / D) - hertz_energy(delta - h, K, 1 / D)) / (2 * h)
        assert hertz_force(delta, 0.0, K, 0.0, 1 / D) == pytest.approx(numeric, rel=1e-6)


def test_contact_force_is_never_attractive():
    # separating fast at small overlap: the formula would pull; the law returns 0
    assert hertz_force(1e-6, -10.0, K, 5e3 * MASS, 1 / D) == 0.0
    assert hertz_force(1e-4, -0.01, K, 5e3 * MASS, 1 / D) > 0.0


def random_gas(rng, n, channel, speed=0.3):
    """n spheres on a jittered lattice inside ``channel``, random velocities of ~speed."""
    width = channel["width"]
    length = channel["length"]
    nx = int((width - D) // (1.4 * D))
    xs = (np.arange(nx) - (nx - 1) / 2) * 1.4 * D
    ys = np.arange(int(length // (1.4 * D))) * 1.4 * D + 0.7 * D
    grid = np.array([(x, y) for y in ys for x in xs])
    pos = grid[rng.choice(len(grid), n, replace=False)]
    pos += rng.uniform(-0.1 * D, 0.1 * D, pos.shape)
    vel = rng.normal(0.0, speed, pos.shape)
    return pos, vel


@pytest.mark.parametrize("method,bound", [("gear5", 1e-6), ("verlet", 1e-4)])
def test_undamped_gas_conserves_energy(rng, method, bound):
    channel = {"shape": "straight", "width": 0.12, "length": 0.3}
    pos, vel = random_gas(rng, 80, channel)
    sim = Simulator(Scene.from_dict(scene_dict(
        particles={"positions": pos.tolist(), "velocities": vel.tolist()},
        contacts={"particle": {"k_n": K, "gamma_n": 0.0}, "wall": {"k_n": K, "gamma_n": 0.0}},
        channel=channel, integrator={"method": method})))
    drift = energy_drift(sim, 20, 0.05)
    assert len(sim.pair_events) > 100 and len(sim.wall_events) > 20  # it really collided
    assert drift < bound


def test_undamped_sawtooth_conserves_energy(rng):
    """Walls with corners and tips: every vertex contact is counted once, and the wall force
    is conservative (energy bound with the independent brute-force energy above)."""
    ch = SawtoothChannel(cells=3, passage_width=0.016, depth=0.03, beta=math.radians(72))
    geom = channel_geometry(ch, R)
    pos = geom.all_sites()[rng.choice(geom.capacity, 30, replace=False)]
    vel = rng.normal(0.0, 0.3, pos.shape)
    sim = Simulator(Scene.from_dict(scene_dict(
        particles={"positions": pos.tolist(), "velocities": vel.tolist()},
        contacts={"particle": {"k_n": K, "gamma_n": 0.0}, "wall": {"k_n": K, "gamma_n": 0.0}},
        channel={"shape": "sawtooth", "cells": 3, "passage_width": 0.016, "depth": 0.03})))
    drift = energy_drift(sim, 20, 0.05)
    assert len(sim.wall_events) > 20
    # gear5's error depends on the collisions met: 3e-7 to 1.2e-6 over seeds here; a corner
    # counted twice, or a non-conservative wall force, gives 1e-3 and more
    assert drift < 2e-6


def test_wall_contact_across_the_periodic_seam():
    """A sphere grazing a tooth tip while it wraps from y = 0+ to y = period-: the contact
    must go on with the tip's other image (energy conserved, contact felt)."""
    sim = Simulator(Scene.from_dict(scene_dict(
        particles={"positions": [[0.00205, 0.004]], "velocities": [[0.0, -0.3]]},
        contacts={"wall": {"k_n": K, "gamma_n": 0.0}},
        channel={"shape": "sawtooth", "cells": 3, "passage_width": 0.016, "depth": 0.0254})))
    drift = energy_drift(sim, 50, 0.001)
    assert sim.state.image[0] == -1  # it wrapped
    assert len(sim.wall_events) == 1 and sim.velocities[0, 0] < 0  # the tip pushed it
    assert drift < 1e-6
