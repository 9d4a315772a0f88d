# SPDX-License-Identifier: MIT
"""Channel geometry: dimensions, the per-bin wall lookup against brute force, the inside test."""
import math

import numba
import numpy as np
import pytest

from sawtooth_twin.engine.channels import SawtoothChannel, StraightChannel
from sawtooth_twin.engine.geometry import channel_geometry, wall_list_reach
from sawtooth_twin.engine.kernels.walls import build_wall_items, wall_item_forces
from tests.support import R

K, GM, INV_D = 1e4, 0.0, 1 / (2 * R)
REACH = wall_list_reach(R)


def sawtooth(**kw):
    args = dict(cells=4, passage_width=0.016, depth=0.0254, beta=math.radians(72))
    args.update(kw)
    return SawtoothChannel(**args)


@pytest.mark.parametrize("alpha_deg", [0.0, 30.0, 72.0])
def test_cell_length_and_teeth(alpha_deg):
    ch = sawtooth(alpha=math.radians(alpha_deg))
    geom = channel_geometry(ch, R)
    L = 0.0254 * (math.tan(math.radians(72)) + math.tan(math.radians(alpha_deg)))
    assert geom.cell_length == pytest.approx(L)
    right = geom.polylines[0]
    assert right[0].tolist() == [0.008, 0.0]
    assert right[-1] == pytest.approx([0.008, 4 * L])
    assert right[:, 0].max() == pytest.approx(0.008 + 0.0254)
    # the long face makes beta with the x axis
    long = right[2] - right[1]
    assert math.degrees(math.atan2(abs(long[1]), abs(long[0]))) == pytest.approx(72.0)


def test_left_wall_is_mirrored_and_shifted():
    ch = sawtooth(shift=0.5)
    geom = channel_geometry(ch, R)
    right, left = geom.polylines
    assert np.allclose(left[:, 0], -right[:, 0])
    assert np.allclose(left[:, 1] - right[:, 1], 0.5 * geom.cell_length)


def brute_wall_forces(pos, walls):
    """Every segment and vertex of the walls, no bins (independent of the kernel's lookup)."""
    out = np.zeros_like(pos)
    a, e, length = walls.seg_a, walls.seg_e, walls.seg_len
    arr = walls.arrays
    for i, p in enumerate(pos):
        points = []
        for s in range(len(a)):
            t = (p - a[s]) @ e[s]
            if 0 < t < length[s]:
                points.append(a[s] + t * e[s])
        for v in range(len(arr.vert_p)):
            r = p - arr.vert_p[v]
            if r @ arr.vert_e1[v] <= 0 and r @ arr.vert_e2[v] <= 0:
                points.append(arr.vert_p[v])
        for c in points:
            r = p - c
            dist = np.linalg.norm(r)
            if dist < R:
                delta = R - dist
                out[i] += math.sqrt(delta * INV_D) * K * delta * r / dist
    return out


@numba.njit
def _call(pos, vel, force, walls, inv_bin, since, events, n_events):
    """The step kernel's wall path: the flat item list, then the forces over it."""
    n = len(pos)
    start = np.zeros(n + 1, np.int64)
    wall_i = np.zeros(8 * n, np.int64)
    wall_item = np.zeros(8 * n, np.int64)
    ok = build_wall_items(pos, walls, inv_bin, REACH, start, wall_i, wall_item)
    wall_item_forces(pos, vel, force, walls, start, wall_i, wall_item, R, K, GM, INV_D, True,
                     np.zeros(n, np.bool_), since, np.zeros((n, 4)), 0, events, n_events, False, vel,
                     0.0)
    return ok


@pytest.mark.parametrize("ch", [sawtooth(), sawtooth(alpha=math.radians(40), shift=0.3),
                                StraightChannel(width=0.03, length=0.2)])
def test_listed_wall_forces_equal_brute_force(rng, ch):
    geom = channel_geometry(ch, R)
    y = rng.uniform(0, geom.period, 4000)
    x = rng.uniform(-1, 1, 4000) * (geom.right_profile(y) + 0.002)
    pos = np.column_stack([x, y])
    keep = (geom.clearance(pos) > 0.3 * R)  # inside, overlaps up to 0.7 R
    pos = pos[keep][:1500]
    force = np.zeros_like(pos)
    assert _call(pos, np.zeros_like(pos), force, geom.walls.arrays, 1 / geom.walls.bin_size,
                 np.full(len(pos), -1, np.int64), np.zeros((10, 7)), np.zeros(1, np.int64))
    expected = brute_wall_forces(pos, geom.walls)
    assert np.count_nonzero(np.abs(expected).sum(1)) > 100
    assert np.allclose(force, expected, rtol=1e-9, atol=1e-9)


def test_clearance_is_signed():
    geom = channel_geometry(sawtooth(), R)
    inside = geom.clearance(np.array([[0.0, 0.02]]))[0]
    outside = geom.clearance(np.array([[0.05, 0.02]]))[0]
    assert inside > 0 > outside
