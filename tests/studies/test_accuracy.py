# SPDX-License-Identifier: MIT
"""The accuracy study on tiny budgets: errors are finite and shrink with dt (a, b), study c's
differences and errors follow from its seeds, which equal direct runs, and the check is bypassed
only inside ``unchecked``; the conclusion rule on hand-made rows; the report files read back;
``sweep --fast`` runs the concluded integrator."""
from __future__ import annotations

import copy
import csv
import math
from dataclasses import fields

import numpy as np
import pytest
import yaml

from sawtooth_twin import Scene, SimulationUnstable, Simulator
from sawtooth_twin.cli import main
from sawtooth_twin.engine.integrators import METHODS
from sawtooth_twin.studies.accuracy import analysis, cases, report
from sawtooth_twin.studies.accuracy.run import run_studies
from sawtooth_twin.studies.spec import apply_changes
from tests.reference import undamped_hertz_duration
from tests.support import MASS, ROOT, TABLE_I, R

DTS = {"gear5": [1e-6, 1.6e-5], "verlet": [1e-6, 1.6e-5]}


def small_scene() -> dict:
    """The standard scene cut to two cells at fill 0.4 (a quick drift run)."""
    return apply_changes(cases.standard_scene(), {"channel.cells": 2, "particles.fill": 0.4})


def rows_of(study) -> list:
    return run_studies([study], workers=0, progress=False)


# ----------------------------------------------------------------------------- a

def test_collision_errors_are_finite_and_restitution_error_shrinks_with_dt():
    collisions = cases.collision_cases(speeds=(0.5,))
    rows = rows_of(analysis.collision_study(DTS, cases=collisions, repeats=1))
    assert len(rows) == 2 * 2 * 2  # methods x dts x (restitution, duration)
    for m in DTS:
        fine, coarse = (next(r for r in rows if (r.method, r.dt, r.quantity)
                             == (m, dt, "restitution")) for dt in DTS[m])
        assert math.isfinite(fine.error) and math.isfinite(coarse.error)
        assert 0 < fine.error < coarse.error, m
        assert 0.0 < fine.value < 1.0 and 0.0 < fine.reference < 1.0
        for dt in DTS[m]:
            dur = next(r for r in rows if (r.method, r.dt, r.quantity) == (m, dt, "duration"))
            # the engine counts a contact in whole steps: within two steps of the reference
            assert math.isfinite(dur.error)
            assert dur.error * dur.reference <= 2 * dt * (1 + 1e-9), (m, dt)
            assert dur.wall_time > 0 and dur.steps > 0


def test_undamped_collision_reference_is_hertz_closed_form():
    """The study's plumbing (m_eff, k_n, d, speeds) against Hertz's formula, not our code."""
    base = apply_changes(cases.standard_scene(), {"contacts.particle.gamma_n": 0.0,
                                                "contacts.wall.restitution": 1.0})
    collisions = cases.collision_cases(base, speeds=(0.2,))
    assert {c.kind for c in collisions} == {"sphere-sphere", "sphere-wall"}
    for case in collisions:
        m_eff = MASS / 2 if case.kind == "sphere-sphere" else MASS
        k_n = TABLE_I["k_n"] if case.kind == "sphere-sphere" else TABLE_I["k_nw"]
        e, t_c = case.reference()
        assert e == pytest.approx(1.0, abs=1e-8)
        assert t_c == pytest.approx(undamped_hertz_duration(0.2, k_n=k_n, m_eff=m_eff, d=2 * R),
                                    rel=1e-4)  # 2.9433 is given to 5 digits
    rows = rows_of(analysis.collision_study({"verlet": [2e-6]}, cases=collisions, repeats=1))
    (rest,) = [r for r in rows if r.quantity == "restitution"]
    assert rest.error < 1e-4  # verlet conserves energy of an undamped collision closely


# ----------------------------------------------------------------------------- b

def test_trajectory_scene_starts_rolling_without_overlap():
    setup = cases.TrajectorySetup(count=30, speed=0.2)
    data = cases.trajectory_scene(setup)
    scene = Scene.from_dict({**data, "integrator": {"method": "gear5", "dt": 1e-6}})
    p = scene.particles
    assert p.count == 30
    v, w = np.asarray(p.velocities), np.asarray(p.spins)
    assert np.all(np.hypot(v[:, 0], v[:, 1]) <= 0.2)
    slip = v + R * np.stack([-w[:, 1], w[:, 0]], axis=1)  # v_w = (vx - R wy, vy + R wx)
    assert np.max(np.abs(slip)) < 1e-12
    pos = np.asarray(p.positions)
    dist = np.hypot(*(pos[:, None, :] - pos[None, :, :]).transpose(2, 0, 1))
    assert np.min(dist[np.triu_indices(30, 1)]) >= 2 * R * (1 - 1e-9)


def test_trajectory_errors_are_finite_and_shrink_with_dt():
    setup = cases.TrajectorySetup(duration=0.01, checkpoints=2, reference_dt=2e-7, check_dt=4e-7)
    dts = {"gear5": [2e-6, 1e-5], "verlet": [2e-6, 1e-5]}
    rows = rows_of(analysis.trajectory_study(dts, setup=setup))
    (check,) = [r for r in rows if r.quantity == "reference_check"]
    for m in dts:
        fine, coarse = sorted((r for r in rows if r.method == m and r.quantity == "position"),
                              key=lambda r: r.dt)
        assert fine.dt == pytest.approx(2e-6) and coarse.dt == pytest.approx(1e-5)
        assert 0 < fine.error < coarse.error, m
        assert math.isfinite(fine.wall_time)
        if m == "gear5":  # the reference (gear5 at a 10x smaller dt) has converged further
            assert check.error < fine.error
    # whole steps to every checkpoint
    for r in rows:
        if r.quantity == "position":
            span = setup.duration / setup.checkpoints
            assert span / r.dt == pytest.approx(round(span / r.dt), abs=1e-6)


# ----------------------------------------------------------------------------- c

def test_the_check_is_off_only_where_asked():
    """Past the limit a scene is refused, unless the simulator is built with check=False; the
    refusal also holds for a drive set later on a checked one."""
    data = small_scene()
    limit = cases.scene_limit(data, "verlet")
    scene = Scene.from_dict(apply_changes(data, {"integrator.method": "verlet",
                                                 "integrator.dt": 2 * limit}))
    with pytest.raises(SimulationUnstable, match="largest dt"):
        Simulator(scene)
    Simulator(scene, check=False).run(0.01)
    at_limit = Scene.from_dict(apply_changes(data, {"integrator.method": "verlet",
                                                    "integrator.dt": limit}))
    with pytest.raises(SimulationUnstable):  # impacts this fast need a smaller dt or harder k_n
        Simulator(at_limit).set_drive(0.03, 12.0)
    Simulator(at_limit, check=False).set_drive(0.03, 12.0)


def test_drift_study_errors_follow_from_seeds_which_equal_direct_runs():
    data = small_scene()
    limit = cases.round_down(cases.scene_limit(data, "verlet"))
    setup = cases.DriftSetup(seeds=2, duration=0.4, warmup=0.1, reference=("gear5", 1e-5))
    study = analysis.drift_study({"verlet": [limit, 1.5 * limit]}, setup=setup, scene=data)
    rows = rows_of(study)
    drift = {(r.method, r.dt): r for r in rows if r.study == "c" and r.quantity == "drift_speed"}
    seeds = [r for r in rows if r.study == "c_seed"]
    assert set(drift) == {("gear5", 1e-5), ("verlet", limit), ("verlet", 1.5 * limit)}
    assert drift[("verlet", limit)].checked and not drift[("verlet", 1.5 * limit)].checked
    for r in drift.values():
        assert r.status == "ok" and r.runs == 2 and math.isfinite(r.value)
        assert math.isfinite(r.error) and math.isfinite(r.error_stderr)
    # the difference and its error from the seeds' drifts: one run's spread pooled over the
    # checked settings (the unchecked one is left out of the pool)
    by = {(r.method, r.dt, r.seed): r.value for r in seeds}
    ref = np.mean([by[("gear5", 1e-5, s)] for s in (0, 1)])
    pool = [np.array([by[(m, dt, s)] for s in (0, 1)]) for m, dt in (("gear5", 1e-5),
                                                                     ("verlet", limit))]
    spread = math.sqrt(sum(np.sum((v - v.mean()) ** 2) for v in pool) / len(pool))
    for dt in (limit, 1.5 * limit):
        mean = np.mean([by[("verlet", dt, s)] for s in (0, 1)])
        assert drift[("verlet", dt)].error == pytest.approx((mean - ref) / abs(ref))
        assert drift[("verlet", dt)].error_stderr == pytest.approx(spread / abs(ref))
    assert drift[("gear5", 1e-5)].error == 0.0 and drift[("gear5", 1e-5)].reference == ref
    # a seed's drift is the Simulator's own, run by hand
    sim = Simulator(Scene.from_dict(apply_changes(data, {"integrator.method": "verlet",
                                                         "integrator.dt": limit, "seed": 1})))
    sim.run(0.4)
    assert by[("verlet", limit, 1)] == sim.drift_velocity(since=0.1).mean


# ----------------------------------------------------------------------------- conclusion

def _c(method, dt, error, stderr, wall, checked=True, status="ok", ref=False):
    return analysis.Row(study="c", quantity="drift_speed", method=method, dt=dt, checked=checked,
                   runs=8, status=status, value=-0.012 * (1 + error), value_stderr=2e-4,
                   reference=-0.012, reference_stderr=2e-4, error=error, error_stderr=stderr,
                   resolved=abs(error) > 2 * stderr, wall_time=wall,
                   note="the reference" if ref else "")


HAND_MADE = [
    _c("gear5", 2.5e-6, 0.0, 0.01, 2.0, ref=True),
    _c("gear5", 1e-5, 0.01, 0.02, 0.5),
    _c("gear5", 2e-5, 0.10, 0.01, 0.25),            # resolved and > 2 %: an error
    _c("verlet", 1e-5, 0.005, 0.02, 0.4),
    _c("verlet", 1e-4, 0.03, 0.02, 0.05),            # > 2 % but within 2 sigma: accepted
    _c("verlet", 2e-4, 0.08, 0.01, 0.03),            # resolved: an error
    _c("verlet", 2.5e-4, 0.0, 0.01, 0.02),           # after a failure: not accepted
    _c("verlet", 5e-4, 0.0, 0.01, 0.01, checked=False),  # past the check: no candidate
    _c("verlet", 1e-3, math.nan, math.nan, math.nan, checked=False, status="unstable in 8 of 8"),
]


def test_conclusion_is_the_cheapest_accepted_checked_setting():
    c = analysis.conclude(HAND_MADE)
    assert (c.method, c.dt) == ("verlet", 1e-4)
    assert c.speedup == pytest.approx(0.5 / 0.05)
    assert set(c.passing) == {("gear5", 2.5e-6), ("gear5", 1e-5), ("verlet", 1e-5),
                              ("verlet", 1e-4)}
    assert analysis.conclude([r for r in HAND_MADE if r.method == "gear5"]).dt == 1e-5
    assert analysis.conclude([]) is None


def _a(method, dt, error):
    return analysis.Row(study="a", quantity="restitution", method=method, dt=dt, runs=6,
                        value=0.7 * (1 + error), reference=0.7, error=error, wall_time=1e-3,
                        note="largest of 6 collisions: sphere-wall at 0.5 m/s")


def test_a_setting_must_also_keep_its_collisions():
    """With study a, a setting whose single collisions miss their restitution by more than the
    tolerance (at any study-a dt up to the first at or above it) is no candidate, and nor is
    one beyond study a's reach; without study a the drift alone decides."""
    fine = [_a("gear5", 1e-5, 1e-4), _a("gear5", 3e-5, 1e-3), _a("verlet", 1e-5, 1e-4),
            _a("verlet", 9.7e-5, 0.005)]   # 9.7e-5 >= 0.95 x 1e-4: it stands for verlet 1e-4
    c = analysis.conclude(HAND_MADE + fine)
    assert (c.method, c.dt) == ("verlet", 1e-4) and c.collisions_checked
    bent = fine[:-1] + [_a("verlet", 9.7e-5, 0.05)]
    c = analysis.conclude(HAND_MADE + bent)
    assert (c.method, c.dt) == ("verlet", 1e-5)  # the cheaper verlet 1e-4 bends a bounce by 5 %
    assert ("verlet", 1e-4) not in c.passing and ("gear5", 1e-5) in c.passing
    short = fine[:-1] + [_a("verlet", 5e-5, 0.001)]  # study a stops short of 1e-4
    assert ("verlet", 1e-4) not in analysis.conclude(HAND_MADE + short).passing
    assert math.isnan(analysis.collision_error(short, "verlet", 1e-4))  # not measured
    assert not analysis.conclude(HAND_MADE).collisions_checked


def test_report_files_read_back(tmp_path):
    rows = HAND_MADE + [
        analysis.Row(study="a", quantity=q, method=m, dt=dt, value=np.float64(0.7),
                reference=0.7001, error=np.float64(dt * 10), wall_time=1e-3 / dt * 1e-6,
                steps=np.int64(100), note="largest of 6 collisions: x")
        for m in METHODS for dt in (1e-6, 1e-5, 1e-4) for q in ("restitution", "duration")] + [
        analysis.Row(study="b", quantity="reference_check", method="gear5", dt=2e-7, error=2e-8),
        *[analysis.Row(study="b", quantity="position", method=m, dt=dt, error=dt * 0.1,
                  reference_stderr=2e-8, resolved=True, wall_time=1e-8 / dt)
          for m in METHODS for dt in (1e-6, 1e-5)]]
    csv_path, md_path, png_path = report.write_report(rows, tmp_path, command="test",
                                                   wall_time=1.0)
    with open(csv_path, newline="") as fh:  # the csv module, not our reader
        records = list(csv.DictReader(fh))
    assert len(records) == len(rows)
    assert list(records[0]) == [f.name for f in fields(analysis.Row)]
    for rec, row in zip(records, rows):
        assert rec["study"] == row.study and float(rec["dt"]) == row.dt
        assert float(rec["value"]) == row.value or math.isnan(row.value)  # numbers, any type
        assert (math.isnan(row.error) and rec["error"] == "nan") or \
            float(rec["error"]) == row.error
    back = report.read_csv(csv_path)
    for a, b in zip(back, rows):
        for f in fields(analysis.Row):
            x, y = getattr(a, f.name), getattr(b, f.name)
            assert x == y or (isinstance(x, float) and math.isnan(x) and math.isnan(y)), f.name
    import matplotlib.image

    img = matplotlib.image.imread(png_path)
    assert img.ndim == 3 and img.shape[1] > 2 * img.shape[0]  # three panels side by side
    md = md_path.read_text()
    assert "verlet at dt = 0.0001 s" in md and "10.0x faster" in md
    for r in HAND_MADE:
        assert f"| {r.method} | {r.dt:.3g} |" in md


# ----------------------------------------------------------------------------- the commands

@pytest.mark.dask
def test_sweep_fast_runs_the_concluded_integrator(tmp_path):
    spec = tmp_path / "tiny.yaml"
    spec.write_text(yaml.safe_dump({"scene": copy.deepcopy(small_scene()), "seeds": 1,
                                    "run": {"duration": 0.05}}))
    out = tmp_path / "tiny.csv"
    assert main(["sweep", str(spec), "--fast", "--workers", "1", "--out", str(out),
                 "--quiet"]) == 0
    with open(out, newline="") as fh:
        (row,) = list(csv.DictReader(fh))
    assert row["status"] == "ok"
    assert row["method"] == analysis.FAST_INTEGRATOR["method"]
    assert float(row["dt"]) == analysis.FAST_INTEGRATOR["dt"]
    for extra in (["--dt", "1e-5"], ["--method", "gear5"]):
        with pytest.raises(SystemExit) as exc:
            main(["sweep", str(spec), "--fast", *extra, "--out", str(out)])
        assert exc.value.code == 2


def test_fast_integrator_is_accepted_by_the_standard_scene():
    assert analysis.FAST_INTEGRATOR["method"] in METHODS
    assert analysis.FAST_INTEGRATOR["dt"] <= cases.scene_limit(cases.standard_scene(),
                                                        analysis.FAST_INTEGRATOR["method"])


def test_accuracy_command_refuses_bad_budgets(capsys):
    assert main(["accuracy", "--seeds", "1"]) == 2
    assert "--seeds = 1" in capsys.readouterr().err
    assert main(["accuracy", "--warmup", "5", "--duration", "4"]) == 2
    with pytest.raises(SystemExit):
        main(["accuracy", "--only", "d"])


def test_fast_integrator_is_the_committed_conclusion():
    """FAST_INTEGRATOR must follow docs/accuracy when the study is rerun."""
    path = ROOT / "docs" / "accuracy" / "accuracy.csv"
    if not path.exists():
        pytest.skip("no committed accuracy study")
    c = analysis.conclude(report.read_csv(path))
    assert {"method": c.method, "dt": c.dt} == analysis.FAST_INTEGRATOR
