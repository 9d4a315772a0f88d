# SPDX-License-Identifier: MIT
"""Sweeps: spec checks, rows equal to direct Simulator runs on a real Dask LocalCluster, resume
after an interrupted file, the --scheduler path and the laps stopping rule."""
from __future__ import annotations

import copy
import csv
import json
import math

import numpy as np
import pytest
import yaml

from sawtooth_twin import Scene, SceneError, SimulationUnstable, Simulator
from sawtooth_twin.cli import main
from sawtooth_twin.engine.geometry import FACES
from sawtooth_twin.studies.protocol import ADDED_COLUMNS, advance, laps_done, run_one
from sawtooth_twin.studies.spec import (
    OBSERVABLE_COLUMNS,
    RunLength,
    SpecError,
    apply_changes,
    load_spec,
    parse_spec,
)
from sawtooth_twin.studies.store import csv_cell
from sawtooth_twin.studies.sweep import run_sweep
from tests.support import ROOT, scene_dict

CELLS = 2
SMALL = scene_dict(particles={"fill": 0.4, "tracer_fraction": 0.1},
                   contacts={"particle": {"k_n": 1e4, "gamma_n": 5e3},
                             "wall": {"k_n": 1e4, "gamma_n": 1.3e4}},
                   base={"mu_s": 0.5, "mu_d": 0.4}, drive={"amplitude": 0.0075, "frequency": 5.0},
                   channel={"shape": "sawtooth", "cells": CELLS, "passage_width": 0.016,
                            "depth": 0.0254, "alpha_deg": 0.0, "beta_deg": 72.0})
PERIOD = CELLS * 0.0254 * math.tan(math.radians(72.0))  # L = h (tan beta + tan alpha)
# sim_time is compared in whole steps (steps_of), never as a float
FLOAT_COLUMNS = ("dt", "laps", "drift_speed", "drift_stderr", "gamma_over_90",
                 "gamma_in_window", "contact_duration", "contact_duration_stderr",
                 "kinetic_energy",
                 *(f"gamma_over_90_{f}" for f in FACES))
INT_COLUMNS = ("spheres", "wall_collisions", "contact_count",
               *(f"wall_collisions_{f}" for f in FACES))


def spec(**keys) -> dict:
    return {"scene": copy.deepcopy(SMALL), "grid": {"particles.fill": [0.2, 0.4]}, "seeds": 2,
            "run": {"duration": 0.05, "warmup": 0.01}, **keys}


def read(path) -> list[dict]:
    with open(path, newline="") as fh:  # the csv module, not our reader
        return list(csv.DictReader(fh))


def same(a: float, b: float) -> bool:
    return a == b or (math.isnan(a) and math.isnan(b))


def small_sim(fill: float, seed: int) -> Simulator:
    d = copy.deepcopy(SMALL)
    d["particles"]["fill"] = fill
    d["seed"] = seed
    return Simulator(Scene.from_dict(d))


def direct(fill: float, seed: int, duration: float):
    """The same run done by hand with the Simulator: (simulator, initial unwrapped y)."""
    sim = small_sim(fill, seed)
    y0 = sim.unwrapped_positions[:, 1]
    sim.run(duration)
    return sim, y0


def checked_run(fill: float, seed: int, every: int, last: int):
    """A run by hand to step ``last``, pausing every ``every`` steps and at ``last``:
    (simulator, initial unwrapped y, [(step, laps) at each pause]), laps computed here."""
    sim = small_sim(fill, seed)
    y0 = sim.unwrapped_positions[:, 1]
    checks = []
    while sim.step_count < last:
        sim.run_steps(min(every, last - sim.step_count))
        checks.append((sim.step_count,
                       float(np.mean(np.abs(sim.unwrapped_positions[:, 1] - y0)) / PERIOD)))
    return sim, y0, checks


def steps_of(row: dict) -> int:
    """The row's sim_time in whole steps of its dt (exact: sim_time is steps * dt)."""
    return round(float(row["sim_time"]) / float(row["dt"]))


def expected_observables(sim: Simulator, y0: np.ndarray, warmup: float) -> dict:
    drift = sim.drift_velocity(since=warmup)
    gamma, faces = sim.post_collision_angles(since=warmup, by_face=True)
    dur = sim.contact_durations(since=warmup)
    ev = sim.wall_events
    ev = ev[ev[:, 2] * sim.dt >= warmup]
    w = sim.geometry.walls
    item = ev[:, 5].astype(int)  # the wall hit: its start point's (a vertex's) side
    side = np.sign(np.where(item >= 0, w.seg_a[np.maximum(item, 0), 0],
                            w.arrays.vert_p[np.maximum(-1 - item, 0), 0]))
    signed = np.degrees(np.arctan2(-side * ev[:, 3], ev[:, 4])) % 360.0
    samples = sim.samples_since(warmup)
    by_face = {}
    for f in FACES:
        on = gamma[faces == f]
        by_face[f"wall_collisions_{f}"] = len(on)
        by_face[f"gamma_over_90_{f}"] = float(np.count_nonzero(on > 90) / len(on)) if len(on) \
            else math.nan
    return {**by_face, "spheres": sim.scene.particles.count, "dt": sim.dt,
            "steps": sim.step_count,
            "laps": float(np.mean(np.abs(sim.unwrapped_positions[:, 1] - y0)) / PERIOD),
            "drift_speed": drift.mean, "drift_stderr": drift.stderr,
            "wall_collisions": len(gamma),
            "gamma_over_90": float(np.count_nonzero(gamma > 90) / len(gamma)) if len(gamma)
            else math.nan,
            # 10-degree bins by integer division; 180 deg itself in the last bin
            "gamma_histogram": np.bincount(np.minimum(gamma // 10, 17).astype(int),
                                           minlength=18).tolist(),
            "signed_gamma_histogram": np.bincount(np.minimum(signed // 10, 35).astype(int),
                                                  minlength=36).tolist(),
            "gamma_in_window": float(np.mean((signed >= 90) & (signed <= 198))) if len(signed)
            else math.nan,
            "kinetic_energy": float(np.mean(samples[:, 2])) / sim.scene.particles.count,
            "contact_count": len(dur), "contact_duration": float(np.mean(dur)) if len(dur)
            else math.nan,
            "contact_duration_stderr": float(np.std(dur, ddof=1) / math.sqrt(len(dur)))
            if len(dur) > 1 else math.nan}


def check_row(row: dict, want: dict) -> None:
    for col in FLOAT_COLUMNS:
        assert same(float(row[col]), want[col]), (col, row[col], want[col])
    for col in INT_COLUMNS:
        assert int(row[col]) == want[col], col
    assert steps_of(row) == want["steps"]
    assert json.loads(row["gamma_histogram"]) == want["gamma_histogram"]
    assert json.loads(row["signed_gamma_histogram"]) == want["signed_gamma_histogram"]


# ----------------------------------------------------------------------------- the spec

@pytest.mark.parametrize("change,match", [
    ({"grid": {"particles.fill": 0.3}}, "grid.particles.fill must be a non-empty list"),
    ({"grid": {"particles.fill": []}}, "grid.particles.fill must be a non-empty list"),
    ({"grid": {"particles.fill": [0.2, 0.2]}}, "lists 0.2 twice"),
    ({"grid": {"seed": [0, 1]}}, "seeds: N"),
    ({"grid": {"drive.frequency": {"logspace": [1, 2, 3]}}}, "linspace"),
    ({"zip": {"drive.frequency": [5.0, 6.0], "drive.amplitude": [0.005]}}, "equal lengths"),
    ({"zip": {"particles.fill": [0.1, 0.3]}}, "particles.fill is swept twice"),
    ({"set": {"particles.fill": 0.5}}, "both in set and swept"),
    ({"seeds": 0}, "seeds = 0; allowed"),
    ({"seeds": [1, 1]}, "repeats a seed"),
    ({"seeds": [-1]}, "allowed: a count"),
    ({"run": {"duration": 1.0, "laps": 2}}, "exactly one of duration"),
    ({"run": {"laps": 2}}, "max_duration"),
    ({"run": {"duration": 1.0, "warmup": 1.0}}, "shorter than run.duration"),
    ({"run": {"duration": -1.0}}, r"run.duration = -1.0; allowed"),
    ({"run": {"duration": 1.0, "max_duration": 3.0}}, "max_duration belongs to run.laps"),
    ({"run": {"duraton": 1.0}}, "unknown key 'duraton'"),
    ({"columns": ["drift", "laps"]}, "unknown column 'drift'"),
    ({"grids": {}}, "unknown key 'grids'; allowed keys"),
    ({"scene": "no_such_scene"}, "no scene 'no_such_scene'"),
    ({"set": {"particles.fill.x": 1}}, "particles.fill is 0.4, not a block"),
])
def test_bad_specs_name_the_key(change, match):
    with pytest.raises(SpecError, match=match):
        parse_spec(spec(**change))


def test_unknown_scene_key_fails_with_the_scenes_message():
    with pytest.raises(SceneError, match="unknown key 'fil'.*allowed keys: radius"):
        parse_spec(spec(grid={"particles.fil": [0.2, 0.4]}))
    with pytest.raises(SceneError, match=r"particles.fill = 1.5 is outside the allowed range"):
        parse_spec(spec(grid={"particles.fill": [1.5, 0.4]}))  # the first run is built


def test_tasks_are_the_product_of_grid_zip_and_seeds():
    s = parse_spec(spec(grid={"particles.fill": [0.2, 0.4], "drive.frequency": [5.0, 6.0, 7.0]},
                        zip={"drive.amplitude": [0.005, 0.006],
                             "channel.alpha_deg": [0.0, 10.0]},
                        seeds=[3, 5], set={"channel.cells": 3}))
    tasks = s.tasks()
    assert len(tasks) == 2 * 3 * 2 * 2 and len({t.run_id for t in tasks}) == len(tasks)
    combos = set()
    for t in tasks:
        scene = Scene.from_dict(t.scene)  # the values land where the scene reads them
        v = dict(t.values)
        assert scene.particles.fill == v["particles.fill"] and scene.seed == t.seed
        assert scene.drive.frequency == v["drive.frequency"]
        assert scene.drive.amplitude == v["drive.amplitude"]
        assert math.degrees(scene.channel.alpha) == pytest.approx(v["channel.alpha_deg"])
        assert scene.channel.cells == 3
        combos.add((v["particles.fill"], v["drive.frequency"], v["drive.amplitude"], t.seed))
        assert (v["drive.amplitude"], v["channel.alpha_deg"]) in {(0.005, 0.0), (0.006, 10.0)}
    assert len(combos) == len(tasks)
    assert s.fieldnames[:4] == ["particles.fill", "drive.frequency", "drive.amplitude",
                                "channel.alpha_deg"]


def test_ranges_integrator_override_and_deletion():
    s = parse_spec(spec(grid={"particles.fill": {"geomspace": [0.01, 1.0, 3]}}, seeds=None))
    assert [dict(t.values)["particles.fill"] for t in s.tasks()] == pytest.approx([0.01, 0.1, 1])
    assert [t.seed for t in s.tasks()] == [0, 0, 0]  # the base scene's seed
    fast = s.tasks({"method": "verlet", "dt": 2e-5})
    assert all(t.scene["integrator"] == {"method": "verlet", "dt": 2e-5} for t in fast)
    assert not {t.run_id for t in fast} & {t.run_id for t in s.tasks()}
    with pytest.raises(SpecError, match="grid sweeps"):
        parse_spec(spec(grid={"integrator.dt": [1e-5, 2e-5]})).tasks({"dt": 5e-6})
    d = apply_changes(SMALL, {"drive": None, "particles.fill": None, "particles.count": 5})
    assert "drive" not in d and d["particles"]["count"] == 5 and "fill" not in d["particles"]
    assert SMALL["drive"] and SMALL["particles"]["fill"] == 0.4  # the input is untouched


def test_scenes_are_the_slowest_axis_and_keep_each_scenes_run_ids(tmp_path):
    """A ``scenes`` spec runs every listed scene over the grid; a run's id is its scene's,
    so it resumes the runs a single-scene spec of that scene wrote."""
    literal, softer = copy.deepcopy(SMALL), copy.deepcopy(SMALL)
    softer["contacts"]["wall"] = {"k_n": 1e4, "gamma_n": 1.3e3}
    for name, scene in (("literal", literal), ("softer", softer)):
        (tmp_path / f"{name}.yaml").write_text(yaml.safe_dump(scene))
    body = {k: v for k, v in spec().items() if k != "scene"}
    s = parse_spec({**body, "scenes": ["literal.yaml", "softer.yaml"]}, base_dir=tmp_path)
    tasks = s.tasks()
    assert s.fieldnames[:2] == ["scene", "particles.fill"] and len(tasks) == 2 * 2 * 2
    assert [dict(t.values)["scene"] for t in tasks] == ["literal.yaml"] * 4 + ["softer.yaml"] * 4
    for name, scene in (("literal.yaml", literal), ("softer.yaml", softer)):
        alone = parse_spec({**body, "scene": scene}).tasks()
        mine = [t for t in tasks if dict(t.values)["scene"] == name]
        assert [t.run_id for t in mine] == [t.run_id for t in alone]
        assert all(Scene.from_dict(t.scene).wall_contacts == Scene.from_dict(scene).wall_contacts
                   for t in mine)
    for bad, match in ((dict(spec(), scenes=["literal.yaml"]), "exactly one of scene"),
                       ({**body, "scenes": ["literal.yaml"] * 2}, "lists a scene twice"),
                       ({**body, "scenes": []}, "non-empty list of scene names"),
                       ({**body, "scenes": ["literal.yaml"], "grid": {"scene": ["x"]}},
                        "scene cannot be swept")):
        with pytest.raises(SpecError, match=match):
            parse_spec(bad, base_dir=tmp_path)


def test_example_spec_parses():
    s = load_spec(ROOT / "config" / "sweeps" / "example.yaml")
    assert len(s.tasks()) == 8 and set(OBSERVABLE_COLUMNS) <= set(s.fieldnames)


# ----------------------------------------------------------------------------- on Dask

@pytest.mark.dask
def test_local_cluster_rows_equal_direct_runs(tmp_path):
    out = tmp_path / "sweep.csv"
    summary = run_sweep(parse_spec(spec()), out, workers=2, progress=False)
    assert (summary.total, summary.executed, summary.skipped, summary.lost) == (4, 4, 0, ())
    rows = read(out)
    assert sorted((float(r["particles.fill"]), int(r["seed"])) for r in rows) == \
        [(0.2, 0), (0.2, 1), (0.4, 0), (0.4, 1)]
    for row in rows:
        assert row["status"] == "ok" and row["stop"] == "duration" and row["method"] == "gear5"
        sim, y0 = direct(float(row["particles.fill"]), int(row["seed"]), 0.05)
        check_row(row, expected_observables(sim, y0, 0.01))  # bit-identical


def test_the_faces_split_the_wall_collisions_and_their_shares():
    (task,) = parse_spec(spec(seeds=[0], grid={"particles.fill": [0.4]},
                              run={"duration": 1.5, "warmup": 0.1})).tasks()
    row = run_one(task)
    counts = {f: row[f"wall_collisions_{f}"] for f in FACES}
    assert sum(counts.values()) == row["wall_collisions"] > 50
    assert counts["flat"] == 0 and counts["long"] > 0 and counts["short"] > 0  # a sawtooth
    above = sum(n * row[f"gamma_over_90_{f}"] for f, n in counts.items() if n)
    assert above == pytest.approx(row["gamma_over_90"] * row["wall_collisions"], rel=1e-12)
    assert all(math.isnan(row[f"gamma_over_90_{f}"]) for f, n in counts.items() if n == 0)


@pytest.mark.dask
def test_a_csv_from_before_the_added_columns_resumes_with_them_empty(tmp_path):
    """The per-face columns, the signed angles and the kinetic energy came later."""
    s = parse_spec(spec(seeds=[0]))
    out = tmp_path / "old.csv"
    before = [{k: csv_cell(v) for k, v in run_one(t).items()} for t in s.tasks()]
    old_fields = [c for c in s.fieldnames if c not in ADDED_COLUMNS]
    with open(out, "w", newline="") as fh:  # as the sweep wrote it before the columns existed
        w = csv.DictWriter(fh, fieldnames=old_fields, extrasaction="ignore",
                           lineterminator="\n")
        w.writeheader()
        w.writerows(before)
    summary = run_sweep(s, out, workers=1, progress=False)
    assert (summary.skipped, summary.executed) == (2, 0)
    after = read(out)
    assert list(after[0]) == s.fieldnames
    for old, new in zip(before, after):
        assert all(new[c] == "" for c in ADDED_COLUMNS)
        assert {c: new[c] for c in old_fields} == {c: old[c] for c in old_fields}
    # a header that lacks other columns is still another spec's
    with open(out, "w", newline="") as fh:
        csv.writer(fh).writerow([c for c in s.fieldnames if c != "laps"])
    with pytest.raises(SpecError, match="written by another spec"):
        run_sweep(s, out, workers=1, progress=False)


@pytest.fixture(scope="module")
def scheduler():
    from dask.distributed import LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    yield cluster.scheduler_address
    cluster.close()


@pytest.mark.dask
def test_failures_are_rows_and_resume_redoes_only_missing_runs(tmp_path, scheduler):
    spec_file = tmp_path / "failing.yaml"
    spec_file.write_text(yaml.safe_dump(spec(grid={"particles.fill": [0.2, 1.5],
                                                   "contacts.wall.k_n": [1e4, 1e9]},
                                             seeds=[0])))
    out = tmp_path / "failing.csv"
    argv = ["sweep", str(spec_file), "--scheduler", scheduler, "--out", str(out), "--quiet"]
    assert main(argv) == 0
    first = {(r["particles.fill"], r["contacts.wall.k_n"]): r for r in read(out)}
    assert len(first) == 4
    ok, steel = first[("0.2", "10000.0")], first[("0.2", "1000000000.0")]
    assert ok["status"] == "ok"
    assert steel["status"] == "unstable" and "largest dt" in steel["message"]
    with pytest.raises(SimulationUnstable) as refused:  # the message is the engine's own
        Simulator(Scene.from_dict(apply_changes(SMALL, {"particles.fill": 0.2, "seed": 0,
                                                        "contacts.wall.k_n": 1e9})))
    assert steel["message"] == str(refused.value)
    for k_n in ("10000.0", "1000000000.0"):
        bad = first[("1.5", k_n)]
        assert bad["status"] == "scene_error" and "particles.fill = 1.5" in bad["message"]

    # interrupted: one finished row lost entirely, the last one half written
    lines = out.read_text().splitlines(keepends=True)
    header, rows = lines[0], lines[1:]
    out.write_text(header + "".join(rows[:2]) + rows[3][:len(rows[3]) // 2])
    missing = {rows[2].split(",")[3], rows[3].split(",")[3]}  # their run_ids
    summary = run_sweep(load_spec(spec_file), out, scheduler=scheduler, progress=False)
    assert (summary.skipped, summary.executed) == (2, 2)
    final = read(out)
    assert len(final) == 4 and {r["run_id"] for r in final} == {r["run_id"] for r in
                                                                first.values()}
    redone = [r for r in final if r["run_id"] in missing]
    assert len(redone) == 2
    for r in final:  # the same values as the first time, wall times aside
        old = first[(r["particles.fill"], r["contacts.wall.k_n"])]
        assert {k: v for k, v in r.items() if not k.endswith("_time")} == \
            {k: v for k, v in old.items() if not k.endswith("_time")}
    assert run_sweep(load_spec(spec_file), out, scheduler=scheduler,
                     progress=False).executed == 0

    other = parse_spec(spec(columns=["drift_speed"]))
    with pytest.raises(SpecError, match="written by another spec"):
        run_sweep(other, out, scheduler=scheduler, progress=False)


@pytest.mark.dask
def test_laps_stop_at_the_first_check_past_the_target_or_at_the_cap(tmp_path, scheduler):
    """Checks every ``every`` and at the cap, in whole steps; a check counts past the warm-up.
    The row's stop step is the first counted check that meets the target (stop: laps), or the
    cap when none does (stop: max_duration)."""
    laps, every, warmup, cap = 0.004, 0.02, 0.01, 0.1
    s = parse_spec(spec(seeds=[0], run={"laps": laps, "max_duration": cap, "check_every": every,
                                        "warmup": warmup}))
    out = tmp_path / "laps.csv"
    assert run_sweep(s, out, scheduler=scheduler, progress=False).executed == 2
    stops = set()
    for row in read(out):
        dt, fill, stop = float(row["dt"]), float(row["particles.fill"]), steps_of(row)
        chunk, total, warm = round(every / dt), round(cap / dt), round(warmup / dt)
        assert stop <= total
        sim, y0, checks = checked_run(fill, 0, chunk, stop)
        check_row(row, expected_observables(sim, y0, warmup))
        assert float(row["laps"]) == pytest.approx(checks[-1][1], rel=1e-12)
        met = [step for step, done in checks if step > warm and done >= laps]
        stops.add(row["stop"])
        if row["stop"] == "laps":
            assert met and met[0] == stop  # the first check that met the target
        else:
            assert row["stop"] == "max_duration" and stop == total and not met
    # 8 spheres fall short (0.0037 laps at the cap), 17 meet the target at 0.08 s
    assert stops == {"laps", "max_duration"}


def test_a_target_first_met_at_the_caps_own_check_stops_as_laps():
    """The tie: the check at the cap (here off the check grid: 0.11 s with checks every
    0.02 s) is the first to meet the target. The run reached its target in the time allowed:
    stop "laps", at the cap's step; a target just out of reach there gives "max_duration" at
    the same step."""
    fill, every, warmup, cap = 0.4, 0.02, 0.01, 0.11
    probe = small_sim(fill, 0)
    dt = probe.dt
    chunk, total, warm = round(every / dt), round(cap / dt), round(warmup / dt)
    assert total % chunk != 0
    _, _, checks = checked_run(fill, 0, chunk, total)
    assert checks[-1][0] == total
    at_cap = checks[-1][1]
    before = max(done for step, done in checks[:-1] if step > warm)
    assert before < at_cap  # the seeded run drifts: the cap's check is the first at that level
    for target, want in (((before + at_cap) / 2, "laps"), (1.01 * at_cap, "max_duration")):
        sim = small_sim(fill, 0)
        y0 = sim.unwrapped_positions[:, 1]
        length = RunLength(laps=target, max_duration=cap, check_every=every, warmup=warmup)
        assert advance(sim, length) == want
        assert sim.step_count == total
        assert laps_done(sim, y0) == pytest.approx(at_cap, rel=1e-12)
