# SPDX-License-Identifier: MIT
"""The LAMMPS cross-check machinery (bench/lammps): constants, observables, a short joint run.

The tests that run LAMMPS are skipped when ``lmp`` is not installed; the full benchmark
(``python -m bench.lammps.run``, ``make bench-lammps``) is not part of ``make test``.
"""
from __future__ import annotations

import csv
import dataclasses
import math
import shutil

import numpy as np
import pytest

from bench.lammps import run as bench_run
from bench.lammps.analysis import (
    Snapshot,
    contact_codes,
    pair_row,
    parse_lammps_log,
    read_lammps_dump,
)
from bench.lammps.engine_side import engine_snapshots
from bench.lammps.lammps_side import run_lammps
from bench.lammps.workload import Workload
from sawtooth_twin.engine.kernels.contact import hertz_force

no_lmp = pytest.mark.skipif(
    shutil.which("lmp") is None,
    reason="LAMMPS is not installed (no `lmp` on PATH; Debian: apt-get install lammps)")


def needs_lmp(test):
    """Runs LAMMPS: marked ``lammps``, skipped without it."""
    return pytest.mark.lammps(no_lmp(test))

# Four spheres, 0.1 s: 0 and 1 collide head-on (a damped pair contact), 2 and 3 only meet the
# walls and feel the drive (undamped, deterministic in both codes).
START = ((-0.006, 0.03, 0.3, 0.0), (0.008, 0.032, -0.1, 0.0),
         (0.015, 0.09, 0.2, 0.05), (-0.01, 0.12, 0.0, -0.1))


def lammps_hertz(overlap, rate, kn, gamma_n, r_eff, m_eff):
    """LAMMPS's gran/hertz/history normal force as its documentation writes it:
    sqrt(delta R_eff) (K_n delta + gamma_n m_eff v_n), clamped at 0 by limit_damping."""
    return max(0.0, math.sqrt(overlap * r_eff) * (kn * overlap + gamma_n * m_eff * rate))


def test_translated_constants_give_the_engines_force():
    w = Workload(10, gamma_w=0.0)
    c = w.lammps_constants()
    m = w.mass
    for overlap in (1e-6, 3e-5, 2e-4):
        for rate in (-0.3, 0.0, 0.5):
            pair = hertz_force(overlap, rate, w.k_n, w.gamma_n * m / 2, 1 / w.diameter)
            assert lammps_hertz(overlap, rate, c["pair_kn"], c["pair_gamma_n"], w.radius / 2,
                                m / 2) == pytest.approx(pair, rel=1e-12, abs=1e-15)
            wall = hertz_force(overlap, rate, w.k_w, 0.0, 1 / w.diameter)
            assert lammps_hertz(overlap, rate, c["wall_kn"], c["wall_gamma_n"], w.radius,
                                m) == pytest.approx(wall, rel=1e-12, abs=1e-15)


def test_workload_refuses_what_lammps_cannot_model():
    with pytest.raises(ValueError, match="gamma_w"):
        Workload(10, gamma_w=1.3e4)
    with pytest.raises(ValueError, match="count"):
        Workload(1)


def test_contact_codes_match_brute_force(rng):
    w = Workload(60)
    pos = np.column_stack([rng.uniform(-0.018, 0.018, 60), rng.uniform(0, w.length, 60)])
    pos[0] = (0.0, 0.001)
    pos[1] = (0.0, w.length - 0.004)  # touches sphere 0 across the periodic seam
    d = pos[:, None, :] - pos[None, :, :]
    d[..., 1] -= w.length * np.round(d[..., 1] / w.length)
    touching = np.hypot(d[..., 0], d[..., 1]) < w.diameter
    expected = sorted(i * 60 + j for i in range(60) for j in range(i + 1, 60) if touching[i, j])
    assert 1 in expected
    assert contact_codes(pos, w).tolist() == expected


def test_pair_row_counts_new_contacts_and_wall_force():
    w = Workload(3, area_fraction=0.005)  # a corridor 1.4 m long
    vel = np.zeros((3, 2))
    a = np.array([[0.0, 0.1], [0.0, 0.2], [0.0, 0.3]])
    b = np.array([[0.0, 0.1], [0.0, 0.111], [0.5 * w.width - w.radius + 1e-4, 0.3]])
    row = pair_row(Snapshot(0, a, vel), Snapshot(50, b, vel), w)
    assert row["collision_rate"] == pytest.approx(1 / (50 * w.dt * 3))
    assert row["wall_pressure"] == 0.0  # at A no sphere touches a wall
    row = pair_row(Snapshot(0, b, vel), Snapshot(50, b, vel), w)
    assert row["collision_rate"] == 0.0  # still touching: not a new contact
    assert row["wall_pressure"] == pytest.approx(
        w.k_w * math.sqrt(1e-4 / w.diameter) * 1e-4 / (2 * w.length))


@needs_lmp
def test_trajectories_agree_with_lammps(tmp_path):
    """Same start, 0.1 s: the wall-and-drive spheres agree to round-off (mass, drive phase,
    wall constant); the colliding pair differs by LAMMPS's first-order integration of the
    damping (it sees v(t + dt/2)), which halves when LAMMPS's dt halves."""
    w = Workload(4, start=START, area_fraction=0.05)
    kw = dict(warmup_steps=0, steps=10000, sample_every=1000, burst=20)
    run_lammps(w, tmp_path / "a", keep_dump=True, **kw)
    lmp = {s.step: s for s in read_lammps_dump(str(tmp_path / "a" / "snap.dump"))}
    pair_dev = {}
    # verlet is LAMMPS's scheme (round-off only); gear5 differs by its truncation error across
    # the non-smooth wall contacts (measured 2.4e-9 m, 2.2e-7 m/s)
    tol = {"verlet": (1e-12, 1e-10), "gear5": (1e-8, 1e-6)}
    for method in ("gear5", "verlet"):
        snaps, sim, _ = engine_snapshots(w, method, **kw)
        assert len(sim.pair_events) == 1 and len(sim.wall_events) >= 2  # the contacts happened
        for s in snaps:
            ref = lmp[s.step]
            np.testing.assert_allclose(s.pos[2:], ref.pos[2:], rtol=0, atol=tol[method][0])
            np.testing.assert_allclose(s.vel[2:], ref.vel[2:], rtol=0, atol=tol[method][1])
        pair_dev[method] = np.abs(snaps[-1].vel[:2] - lmp[snaps[-1].step].vel[:2]).max()
        assert pair_dev[method] < 3e-4 * 0.4  # of the 0.4 m/s impact
    fine = dataclasses.replace(w, dt=w.dt / 2)
    run_lammps(fine, tmp_path / "b", keep_dump=True, **{k: 2 * v for k, v in kw.items()})
    lmp_fine = {s.step: s for s in read_lammps_dump(str(tmp_path / "b" / "snap.dump"))}
    snaps, _, _ = engine_snapshots(w, "verlet", **kw)
    dev_fine = np.abs(snaps[-1].vel[:2] - lmp_fine[2 * snaps[-1].step].vel[:2]).max()
    assert dev_fine / pair_dev["verlet"] == pytest.approx(0.5, abs=0.1)


@needs_lmp
def test_lammps_log_breakdown_adds_up(tmp_path):
    w = Workload(40)
    res = run_lammps(w, tmp_path, warmup_steps=1000, steps=2000, sample_every=1000, burst=50)
    runs = parse_lammps_log((tmp_path / "log.lammps").read_text())
    assert [r["steps"] for r in runs] == [1000, 2000] and runs[1]["atoms"] == 40
    for r in runs:
        assert sum(r["sections"].values()) == pytest.approx(r["loop_time"], rel=0.02)
    assert res.seconds == pytest.approx(runs[1]["loop_time"] - runs[1]["sections"]["Output"])
    assert [r["step"] for r in res.rows] == [2000]  # the one complete pair (2000, 2050)


@needs_lmp
def test_short_crosscheck_agrees_and_writes_the_report(tmp_path):
    results = bench_run.main(["--sizes", "40", "--repeats", "2", "--duration", "1.0",
                              "--warmup", "0.2", "--out", str(tmp_path)])
    res = results[0]
    for m in ("gear5", "verlet"):
        for obs, z in res["z"][m].items():
            assert abs(z) < 4.0, (m, obs, z, res["physics"])
        assert res["physics"][m]["collision_rate"].blocks == 10
    assert res["physics"]["lammps"]["collision_rate"].mean > 0
    rows = list(csv.DictReader(open(tmp_path / "lammps.csv")))
    speeds = [r for r in rows if r["quantity"] == "particle_steps_per_s"]
    assert sorted(r["code"] for r in speeds) == ["gear5", "lammps", "verlet"]
    assert all(float(r["value"]) > 0 for r in speeds)
    assert "| 40 | ke_x [J] |" in (tmp_path / "lammps.md").read_text()
    assert (tmp_path / "lammps.png").stat().st_size > 10_000

