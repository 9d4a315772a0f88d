# SPDX-License-Identifier: MIT
"""The dense packing of one cell (sawtooth_twin.engine.packing), checked by brute force here.

The checks below do not use the packer's helpers: pair distances are computed over explicitly
tiled neighbour cells, and clearances with the geometry's own ``wall_clearance`` on a long
corridor (the cell's sites moved into a middle cell, so every nearby wall segment exists).
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from sawtooth_twin import SceneError
from sawtooth_twin.engine.channels import (
    Channel,
    SawtoothChannel,
    StraightChannel,
    packing,
    straight,
)
from sawtooth_twin.engine.geometry import build_walls, wall_clearance
from sawtooth_twin.engine.scene import Scene
from tests.support import ROOT

R = 6e-3  # [m] the paper's spheres
ROUND_OFF = 1e-12  # relative: exact lattice contacts are valid

# The calibrated standard cell (bench/calibrate_geometry.py, docs/geometry/calibration.csv),
# as the standard scene has it.
STANDARD = Scene.from_yaml(ROOT / "config" / "scenes" / "standard.yaml").channel


def clearance_fn(ch: Channel):
    walls = build_walls(ch, R)
    return lambda p: wall_clearance(ch, walls, p)


def brute_force_check(ch: Channel, sites: np.ndarray, radius: float = R) -> None:
    """Assert that ``sites`` is a valid packing of one cell of ``ch``, tiling the corridor."""
    L = ch.cell_length
    assert sites.ndim == 2 and sites.shape[1] == 2
    assert np.all(sites[:, 1] >= 0.0) and np.all(sites[:, 1] < L), "y not wrapped into [0, L)"
    lo = 1.0 - ROUND_OFF

    # Pairs: the cell and two neighbours on each side, every pair of distinct spheres.
    tiled = np.concatenate([sites + [0.0, k * L] for k in range(-2, 3)])
    d = np.sqrt(((tiled[:, None, :] - tiled[None, :, :]) ** 2).sum(axis=-1))
    np.fill_diagonal(d, np.inf)
    middle = slice(2 * len(sites), 3 * len(sites))
    if len(sites):
        i, j = np.unravel_index(np.argmin(d[middle]), d[middle].shape)
        assert d[middle][i, j] >= 2.0 * radius * lo, (
            f"spheres {i} and {j % len(sites)} (image {j // len(sites) - 2}) overlap: "
            f"{d[middle][i, j]:.9g} m < {2 * radius:g} m")

    # Walls: a long corridor of the same cells, the sites placed in its middle cell.
    long = replace(ch, cells=max(ch.cells, 7))
    mid = long.cells // 2
    c = clearance_fn(long)(sites + [0.0, mid * L])
    assert np.all(c >= radius * lo), f"a sphere cuts a wall: clearance {c.min():.9g} m"
    # The cell's own clearance function must agree (it is what the engine uses).
    c0 = clearance_fn(ch)(sites)
    np.testing.assert_allclose(c0, c, rtol=0, atol=1e-12)


@pytest.fixture(scope="module")
def standard_sites() -> np.ndarray:
    return packing.cell_packing(STANDARD, R, clearance_fn(STANDARD))


def test_standard_cell_holds_21(standard_sites):
    assert len(standard_sites) == 21
    brute_force_check(STANDARD, standard_sites)


def test_standard_cell_is_not_borderline():
    """21 fits with room to spare and 22 is clearly too many (calibration: 21 fits up to
    1.013 R, 22 only up to 0.985 R), so small changes of the method keep the count."""
    assert packing.max_radius(STANDARD, R, 21, restarts=4) > 1.005 * R
    assert packing.max_radius(STANDARD, R, 22, restarts=4) < 0.995 * R


def test_sawtooth_deterministic(standard_sites):
    # a search from scratch, past both caches (memory and disk)
    again = np.array(packing.swelling_search(replace(STANDARD, cells=1), R))
    assert again.shape == standard_sites.shape
    assert np.array_equal(again, standard_sites)
    # The caller gets a fresh array each time: modifying it does not touch the cache.
    again[:] = 0.0
    assert np.array_equal(packing.cell_packing(STANDARD, R, clearance_fn(STANDARD)),
                          standard_sites)


@pytest.mark.parametrize("alpha_deg, shift, cells", [(20.0, 0.5, 3), (40.0, 0.97, 1)])
def test_other_sawtooth_cells_are_valid(alpha_deg, shift, cells):
    ch = SawtoothChannel(cells=cells, passage_width=14e-3, depth=14e-3,
                 alpha=math.radians(alpha_deg), beta=math.radians(72.0), shift=shift)
    sites = packing.cell_packing(ch, R, clearance_fn(ch))
    assert len(sites) >= 3
    brute_force_check(ch, sites)


def test_straight_one_row_hand_count():
    # Width just above a diameter: one file of spheres, floor(L / 2R) of them.
    L = 100e-3
    ch = StraightChannel(cells=1, width=2 * R * 1.01, length=L)
    sites = packing.cell_packing(ch, R, clearance_fn(ch))
    assert len(sites) == math.floor(L / (2 * R)) == 8
    assert np.allclose(sites[:, 0], 0.0)
    brute_force_check(ch, sites)


def test_straight_two_staggered_rows_hand_count():
    # Width 2R + sqrt(3) R: two staggered rows of a hexagonal lattice, L / 2R = 8 per row.
    L = 16 * R
    ch = StraightChannel(cells=1, width=2 * R + math.sqrt(3) * R + 1e-9, length=L)
    sites = packing.cell_packing(ch, R, clearance_fn(ch))
    assert len(sites) == 16
    brute_force_check(ch, sites)


@pytest.mark.parametrize("width, length", [(40e-3, 96e-3), (30e-3, 100e-3), (60e-3, 35e-3),
                                           (25e-3, 12e-3)])
def test_straight_wide_channels_are_valid(width, length):
    ch = StraightChannel(cells=2, width=width, length=length)
    sites = packing.cell_packing(ch, R, clearance_fn(ch))
    brute_force_check(ch, sites)
    # Never worse than the plain square arrangement of the hand count.
    rows = math.floor((width - 2 * R) / (2 * R)) + 1
    assert len(sites) >= rows * math.floor(length / (2 * R))


def test_straight_deterministic():
    ch = StraightChannel(cells=1, width=30e-3, length=100e-3)
    a = packing.cell_packing(ch, R, clearance_fn(ch))
    straight.row_packing.cache_clear()
    b = packing.cell_packing(ch, R, clearance_fn(ch))
    assert np.array_equal(a, b)


def test_wrong_clearance_is_refused():
    """The packing is checked against the clearance the caller passes."""
    ch = StraightChannel(cells=1, width=2 * R * 1.01, length=96e-3)
    with pytest.raises(ValueError, match="not valid"):
        packing.cell_packing(ch, R, lambda p: clearance_fn(ch)(p) - 1e-4)


SMALL_CELL = SawtoothChannel(cells=2, passage_width=14e-3, depth=14e-3,
                     alpha=math.radians(20.0), beta=math.radians(72.0), shift=0.5)


@pytest.fixture
def own_cache(tmp_path, monkeypatch):
    """A packing cache of this test's own (the machine's stays untouched), empty memory caches
    before and after."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    packing.forget_packings()
    yield tmp_path
    packing.forget_packings()


def test_packings_are_kept_on_disk_and_checked_when_read(own_cache):
    first = packing.cell_packing(SMALL_CELL, R, clearance_fn(SMALL_CELL))
    files = list(packing.cache_dir().glob("*.npy"))
    assert len(files) == 1 and packing.cache_dir().is_relative_to(own_cache)
    packing.forget_packings()
    other_cells = replace(SMALL_CELL, cells=5)  # the key is the cell's shape, not the count
    # With a budget of no work at all a search would be refused: this packing is the disk's.
    kept = packing.swelling_packing(other_cells, R, what="the small cell", advice="-", budget=0)
    assert np.array_equal(kept, first)

    # A damaged file, or one whose sites are no valid packing, is searched again.
    for damage in (b"not a numpy file", None):
        if damage is None:
            moved = first.copy()
            moved[0, 0] += 0.5 * R  # into the wall or into a neighbour
            np.save(files[0], moved)
        else:
            files[0].write_bytes(damage)
        packing.forget_packings()
        for refusal in packing.cache_dir().glob("*.txt"):  # so only a search can refuse
            refusal.unlink()
        with pytest.raises(SceneError, match="work budget of 0 terms"):  # not read: searched
            packing.swelling_packing(SMALL_CELL, R, what="the small cell", advice="-", budget=0)
        assert np.array_equal(packing.cell_packing(SMALL_CELL, R, clearance_fn(SMALL_CELL)),
                              first)
        assert np.array_equal(np.load(files[0]), first)  # and written again


def test_a_cell_over_the_work_budget_is_refused_and_the_refusal_kept(own_cache):
    """The budget counts work terms, not seconds: with a budget far below what this cell
    needs (about 1e7) the search stops early, the same way every time."""
    ask = {"what": "the small cell", "advice": "a larger budget", "budget": 1e5}
    with pytest.raises(SceneError, match=r"the small cell.*work budget of 1e\+05 terms"):
        packing.swelling_packing(SMALL_CELL, R, **ask)
    (kept,) = packing.cache_dir().glob("*.txt")
    kept.write_text(kept.read_text() + " (kept)")
    packing.forget_packings()
    with pytest.raises(SceneError, match=r"work budget.*\(kept\)"):  # read, not searched again
        packing.swelling_packing(SMALL_CELL, R, **ask)
    # once a default budget has packed the cell, the stored packing wins over that refusal
    found = packing.cell_packing(SMALL_CELL, R, clearance_fn(SMALL_CELL))
    packing.forget_packings()
    assert np.array_equal(packing.swelling_packing(SMALL_CELL, R, **ask), found)
