# SPDX-License-Identifier: MIT
"""The paper's figures (sawtooth_twin/studies/paper/): the pooling and fitting arithmetic
against hand computations, the join of CSV rows with their scenes, the three readings of
Table I the figures compare, the figures and their checks of the paper's claims drawn from a
small real sweep, and every committed figure spec builds scenes the engine accepts."""
import csv
import json
import math
import re
from dataclasses import replace

import numpy as np
import pytest
import yaml

from sawtooth_twin import Scene
from sawtooth_twin.cli import main
from sawtooth_twin.engine.contact_reference import hertz_collision
from sawtooth_twin.engine.limits import check_scene
from sawtooth_twin.studies.paper.amplitude import grows, local_maxima, peak
from sawtooth_twin.studies.paper.calibration import WALL_SERIES, dilute_calibration, wall_series
from sawtooth_twin.studies.paper.figures import errorbar, mm, neighbour_exponents
from sawtooth_twin.studies.paper.fill import figure2, figure8
from sawtooth_twin.studies.paper.fits import power_law
from sawtooth_twin.studies.paper.readings import OPEN_LABEL, label, restitutions, run_note
from sawtooth_twin.studies.paper.report import CALIBRATION, PLOTS, make_figures
from sawtooth_twin.studies.paper.runs import Point, load_runs, pool
from sawtooth_twin.studies.paper.verdict import CAUSES, verdict_table
from sawtooth_twin.studies.paper.walls import figure5, figure5_wall
from sawtooth_twin.studies.plotting import pyplot
from sawtooth_twin.studies.protocol import run_one
from sawtooth_twin.studies.spec import SCENE_AXIS, load_spec
from sawtooth_twin.studies.store import csv_cell
from tests.support import MASS, ROOT, R

KEYS = (SCENE_AXIS, "particles.count")
# Two readings of Table I in two cells of the standard channel, 2 s per run
SPEC = {"scenes": ["paper_table1", "standard"],
        "set": {"channel.cells": 2, "particles.fill": None, "particles.initial_speed": 0.1,
                "integrator.method": "verlet", "integrator.dt": 2e-4},
        "grid": {"particles.count": [2, 10, 30]}, "seeds": 2,
        "run": {"duration": 2.0, "warmup": 0.5}}


@pytest.fixture(scope="module")
def small_sweep(tmp_path_factory):
    """The sweep of SPEC (2 scenes x 3 counts x 2 seeds) run row by row, as the sweep's CSV."""
    folder = tmp_path_factory.mktemp("figures")
    spec_path = folder / "tiny.yaml"
    spec_path.write_text(yaml.safe_dump(SPEC))
    spec = load_spec(spec_path)
    rows = [run_one(t) for t in spec.tasks()]
    csv_path = folder / "tiny.csv"
    with open(csv_path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=spec.fieldnames, extrasaction="ignore")
        writer.writeheader()
        writer.writerows({k: csv_cell(v) for k, v in r.items()} for r in rows)
    return spec_path, csv_path, rows


@pytest.fixture(scope="module")
def points(small_sweep):
    spec_path, csv_path, _ = small_sweep
    return pool(load_runs(str(spec_path), csv_path)[0], KEYS)


def test_power_law_recovers_a_known_exponent():
    rng = np.random.default_rng(7)
    x = np.geomspace(0.08, 0.6, 9)
    exact = 3e-3 * x ** 0.6
    b, se, c = power_law(x, exact, np.full(9, 1e-5))
    assert b == pytest.approx(0.6, abs=1e-9) and c == pytest.approx(3e-3, rel=1e-9)
    # 5 % noise: the fit lands within 3 of its standard errors, and the error is not tiny
    noisy = exact * (1 + 0.05 * rng.standard_normal(9))
    b, se, _ = power_law(x, noisy, 0.05 * noisy)
    assert abs(b - 0.6) < 3 * se and 0.01 < se < 0.2
    assert math.isnan(power_law(x[:2], exact[:2], exact[:2])[0])  # too few points
    assert math.isnan(power_law(x, -exact, exact)[0])  # not positive


def test_rows_join_their_scenes_and_pool_over_seeds(small_sweep, points):
    _, _, rows = small_sweep
    assert [(p.values[SCENE_AXIS], p.spheres) for p in points] == \
        [(s, n) for s in ("paper_table1", "standard") for n in (2, 10, 30)]
    for p in points:
        capacity = 21 * 2  # two cells of the standard channel
        mine = [r for r in rows if r["particles.count"] == p.spheres
                and r[SCENE_AXIS] == p.values[SCENE_AXIS]]
        drifts = [-r["drift_speed"] for r in mine]  # the paper's direction is -y
        assert p.phi == pytest.approx(p.spheres / capacity, rel=1e-12)
        assert p.seeds == 2 and p.drift == pytest.approx(np.mean(drifts), rel=1e-12)
        assert p.drift_se == pytest.approx(abs(drifts[0] - drifts[1]) / 2, rel=1e-9)
        hist = np.sum([r["gamma_histogram"] for r in mine], axis=0)
        assert p.gamma_counts.tolist() == hist.tolist()
        assert p.gamma_counts.sum() == sum(r["wall_collisions"] for r in mine)
        signed = np.sum([r["signed_gamma_histogram"] for r in mine], axis=0)
        assert p.signed_counts.tolist() == signed.tolist() and signed.sum() == hist.sum()
        observed = sum(r["sim_time"] - 0.5 for r in mine) * p.spheres  # warm-up 0.5 s
        assert p.wall_rate == pytest.approx(p.gamma_counts.sum() / observed, rel=1e-12)
        for attr in ("contact_duration", "kinetic_energy", "gamma_in_window"):
            finite = [r[attr] for r in mine if math.isfinite(r[attr])]  # nan: none happened
            want = np.mean(finite) if finite else math.nan
            assert getattr(p, attr) == pytest.approx(want, rel=1e-12, nan_ok=True), attr
        assert p.kinetic_energy_se == pytest.approx(
            np.std([r["kinetic_energy"] for r in mine], ddof=1) / math.sqrt(2), rel=1e-9)


def test_a_single_seed_keeps_the_runs_own_error(small_sweep):
    spec_path, csv_path, rows = small_sweep
    runs, _ = load_runs(str(spec_path), csv_path)
    one = [r for r in runs if r.seed == 0]
    for p, r in zip(pool(one, KEYS), one):
        assert p.drift_se == float(r.row["drift_stderr"])


def test_the_readings_labels_are_the_reference_restitutions():
    """Each reading's e and e_w at 0.1 m/s, from the scipy reference with Table I's k_n and
    the damping each scene reads (its wall by restitution: gamma_nw = 1298 1/s)."""
    d = 2 * R
    for scene, gamma_n, gamma_nw in (("paper_table1", 5e3, 1.3e4),
                                     ("table1_wall_decade", 5e3, 1.29847e3),
                                     ("standard", 5e2, 1.29847e3)):
        e = hertz_collision(0.1, k_n=1e4, gamma_n=gamma_n, m_eff=MASS / 2, d=d)[0]
        e_w = hertz_collision(0.1, k_n=1e4, gamma_n=gamma_nw, m_eff=MASS, d=d)[0]
        assert restitutions(scene) == pytest.approx((e, e_w), abs=1e-5), scene
    assert label("standard") == "(c) both a decade lower, the standard: e = 0.89, e_w = 0.65"
    assert label("paper_table1").endswith("e = 0.38, e_w = 0.09")


def test_the_run_note_says_seeds_length_and_error_bars(small_sweep):
    note = run_note(load_spec(small_sweep[0]))
    assert note.startswith("2 seeds (0-1) per point; 2 s per run; the first 0.5 s left out")
    assert "standard error of the mean across seeds" in note
    laps = run_note(load_spec(ROOT / "config" / "sweeps" / "fig2.yaml"))
    assert "4 seeds (0-3)" in laps and "4 laps, at most 1600 s" in laps


def test_open_markers_get_one_legend_entry(points):
    plt = pyplot()
    fig, ax = plt.subplots()
    done = [replace(p, complete=p.seeds) for p in points[:3]]
    errorbar(ax, done, lambda p: p.phi, lambda p: p.drift, lambda p: p.drift_se, label="done")
    assert OPEN_LABEL not in ax.get_legend_handles_labels()[1]  # nothing open, no entry
    for k in range(2):  # two series with a capped point each
        capped = [replace(p, complete=p.seeds - 1) for p in points[3 * k:3 * k + 3]]
        errorbar(ax, capped, lambda p: p.phi, lambda p: p.drift, lambda p: p.drift_se,
                 label=f"series {k}")
    assert ax.get_legend_handles_labels()[1].count(OPEN_LABEL) == 1
    plt.close(fig)


def test_neighbour_exponents_of_a_power_law():
    """A drift ~ phi^0.6 with 5 % errors: every local exponent is 0.6, at the geometric mean
    fill, with the two 5 % errors combined over the log span."""
    phis = np.array([0.1, 0.2, 0.4])
    pts = [replace(_point(), phi=float(x), drift=2e-3 * x ** 0.6, drift_se=1e-4 * x ** 0.6)
           for x in phis]
    for (x, b, se), lo, hi in zip(neighbour_exponents(pts), phis, phis[1:]):
        assert x == pytest.approx(math.sqrt(lo * hi)) and b == pytest.approx(0.6)
        assert se == pytest.approx(math.hypot(0.05, 0.05) / math.log(hi / lo))


def _point(**changes):
    """A bare pooled point (no runs behind it) for the arithmetic tests."""
    fields = dict(values={}, phi=0.1, spheres=1, seeds=4, complete=4, drift=1e-3, drift_se=1e-4,
                  contact_count=0.0, contact_duration=math.nan, contact_duration_se=math.nan,
                  gamma_over_90=math.nan, gamma_over_90_se=math.nan, gamma_counts=np.zeros(18),
                  wall_rate=0.0, passage_width=0.016)
    return Point(**{**fields, **changes})


def test_the_amplitude_of_the_maximum_and_a_systematic_rise():
    amps = [0.0025, 0.005, 0.0075, 0.01]

    def series(drifts, se=1e-5):
        return [_point(values={"drive.amplitude": a}, drift=d, drift_se=se)
                for a, d in zip(amps, drifts)]
    assert peak(series([1e-3, 3e-3, 2e-3, 1e-3])) == (0.005, True)
    assert peak(series([1e-3, 2e-3, 3e-3, 4e-3])) == (0.01, False)  # at the grid's end
    assert local_maxima(series([1e-3, 3e-3, 2e-3, 1e-3])) == [0.005]
    assert local_maxima(series([3e-3, 2e-3, 2.5e-3, 1e-3])) == [0.0075]  # not the largest
    assert local_maxima(series([1e-3, 2e-3, 3e-3, 4e-3])) == []
    assert grows(series([1e-3, 2e-3, 3e-3, 4e-3]))
    assert not grows(series([1e-3, 3e-3, 2e-3, 1e-3]))  # a maximum low in the grid
    assert grows(series([1e-3, 2e-3, 1.9e-3, 4e-3], se=1e-4))  # a dip within the errors


def test_figures_2_and_8_draw_both_readings_and_check_the_standard(points, tmp_path):
    png, lines, checks = figure2(points, tmp_path, "note")
    assert png.stat().st_size > 10_000
    by_fill = [line for line in lines if line.startswith("| 0.")]
    assert [int(line.split("|")[2]) for line in by_fill] == [2, 10, 30]
    assert all(line.count(" ± ") == 2 for line in by_fill)  # a cell per reading
    assert [c.figure for c in checks] == ["Fig 2, dilute regime", "Fig 2, cooperative regime",
                                          "Fig 2, maximum"]
    std = max((p for p in points if p.values[SCENE_AXIS] == "standard"), key=lambda p: p.drift)
    assert checks[2].twin.startswith(f"at {std.phi:.3g} ({mm(std.drift)} mm/s)")
    assert checks[2].within == (0.5 <= std.phi <= 0.7)
    png8, lines8, checks8 = figure8(points, tmp_path, "note")
    assert png8.exists() and any("kinetic energy [uJ]" in line for line in lines8)
    assert [c.figure for c in checks8] == ["Fig 8", "Fig 8, kinetic energy"]


def test_figure_5_on_the_signed_scale_with_the_faces(small_sweep, points, tmp_path):
    _, _, rows = small_sweep
    std = [p for p in points if p.values[SCENE_AXIS] == "standard"]
    for p in std:
        mine = [r for r in rows if r["particles.count"] == p.spheres
                and r[SCENE_AXIS] == "standard"]
        total = sum(r["wall_collisions"] for r in mine)
        assert sum(f.count for f in p.faces.values()) == total == p.gamma_counts.sum()
        # faces only = all contacts minus the tips' (the faces partition the contacts)
        own = [(r["wall_collisions"] * r["gamma_over_90"] - r["wall_collisions_tip"]
                * np.nan_to_num(r["gamma_over_90_tip"]))
               / (r["wall_collisions"] - r["wall_collisions_tip"]) for r in mine]
        assert p.faces_over_90 == pytest.approx(np.mean(own), abs=1e-12)
    fives = [replace(p, values={**p.values, "particles.fill": p.spheres / 42}) for p in points]
    png, lines, checks = figure5(fives, tmp_path, "note")
    assert png.stat().st_size > 10_000
    assert any("largest overlap in the contact's last step" in line for line in lines)
    shares = [line for line in lines if line.startswith("| 0.") and ("(a)" in line
                                                                     or "(c)" in line)]
    assert len(shares) == 6  # a row per fill and reading
    assert [c.figure.split(",")[0] for c in checks] == ["Fig 5"] * 3


def test_figure_5_wall_puts_the_standard_at_its_own_restitution(points, tmp_path):
    fives = [replace(p, values={**p.values, "particles.fill": p.spheres / 42}) for p in points]
    std = [p for p in fives if p.values[SCENE_AXIS] == "standard"]
    swept = [replace(p, values={"contacts.wall.restitution": e, "particles.fill":
                                p.values["particles.fill"]}, gamma_over_90=share)
             for p in std for e, share in ((0.5, 0.25), (0.9, 0.75))]
    png, lines, checks = figure5_wall(swept, fives, tmp_path, "note")
    assert png.stat().st_size > 10_000 and checks == []
    rows = [line for line in lines if line.startswith("| 0.")]
    assert len(rows) == 3 * len(std)  # e_w = 0.5, the standard's 0.65 (from its scene), 0.9
    for p in std:
        mine = [r for r in rows if r.startswith(f"| {p.phi:.3g} |")]
        assert [r.split(" | ")[1] for r in mine] == ["0.5", "0.65 (the standard, fig5)", "0.9"]
        assert mine[0].split(" | ")[2].startswith("25.0 %")
        assert mine[1].split(" | ")[2].startswith(f"{100 * p.gamma_over_90:.1f} %")


def test_figure_5_renders_from_a_csv_without_the_newer_columns(small_sweep, tmp_path):
    spec_path, csv_path, _ = small_sweep
    old = tmp_path / "old.csv"
    with open(csv_path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    keep = [c for c in rows[0] if not c.startswith(("wall_collisions_", "gamma_over_90_",
                                                    "signed_", "gamma_in_", "kinetic"))]
    with open(old, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=keep, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)
    pts = pool(load_runs(str(spec_path), old)[0], KEYS)
    assert all(p.faces is None and p.signed_counts is None for p in pts)
    assert all(math.isnan(p.kinetic_energy) and math.isnan(p.gamma_in_window) for p in pts)
    fives = [replace(p, values={**p.values, "particles.fill": p.spheres / 42}) for p in pts]
    png, lines, _ = figure5(fives, tmp_path, "note")
    assert png.exists() and not any("by the face" in line for line in lines)


def test_every_check_names_its_cause_and_the_table_shows_it(points, tmp_path):
    checks = [*figure2(points, tmp_path, "n")[2], *figure8(points, tmp_path, "n")[2]]
    assert checks and all(c.cause in CAUSES for c in checks)
    lines = verdict_table(checks)
    body = [line for line in lines if line.startswith("| Fig")]
    assert len(body) == len(checks)
    for line, c in zip(body, checks):
        cells = [x.strip() for x in re.split(r"(?<!\\)\|", line)[1:-1]]  # not the escaped |
        assert cells[3] == ("yes" if c.within else "**no**")
        assert cells[4] == ("" if c.within else CAUSES[c.cause])


def test_a_csv_of_another_spec_is_refused(small_sweep, tmp_path):
    spec_path, csv_path, _ = small_sweep
    other = tmp_path / "other.yaml"
    other.write_text(yaml.safe_dump({**SPEC, "grid": {"particles.count": [3]}}))
    with pytest.raises(ValueError, match="not a run of spec"):
        load_runs(str(other), csv_path)


def test_missing_csvs_are_listed_not_invented(tmp_path, capsys):
    pngs, lines = make_figures(tmp_path, only=["fig2", "fig5"])
    assert pngs == []
    assert "no fig2.csv" in (tmp_path / "summary.md").read_text()
    assert any("no fig5.csv" in line for line in lines)
    assert main(["figures", "--data", str(tmp_path), "--only", "fig9"]) == 2
    assert "unknown figure fig9" in capsys.readouterr().err


@pytest.mark.parametrize("name", sorted(p.stem for p in (ROOT / "config" / "sweeps").glob("*.yaml")))
def test_committed_specs_build_scenes_the_engine_accepts(name):
    spec = load_spec(ROOT / "config" / "sweeps" / f"{name}.yaml")
    seen = set()
    for task in spec.tasks():
        key = json.dumps(dict(task.values), sort_keys=True)
        if key in seen:  # seeds change nothing the check looks at
            continue
        seen.add(key)
        check_scene(Scene.from_dict(task.scene))  # raises when it would be refused


def test_figures_pool_over_the_keys_their_specs_sweep():
    for name, (stem, keys, _) in PLOTS.items():
        spec = load_spec(ROOT / "config" / "sweeps" / f"{stem}.yaml")
        assert set(keys) == set(spec.swept_keys), name


def test_calibration_candidates_select_runs_of_committed_specs():
    """Each candidate of the calibration figure names a committed spec and a value it sweeps,
    and the wall series is read off its labels in order."""
    for name, (stem, select) in CALIBRATION.items():
        spec = load_spec(ROOT / "config" / "sweeps" / f"{stem}.yaml")
        values = [dict(t.values) for t in spec.tasks()]
        assert any(all(v.get(k) == x for k, x in select.items()) for v in values), name
    walls = [wall_series(name) for name in CALIBRATION]
    assert [e for w, e in filter(None, walls) if w == WALL_SERIES[0]] == [0.09, 0.3, 0.5, 0.65, 0.8]
    assert [e for w, e in filter(None, walls) if w == WALL_SERIES[1]] == [0.3, 0.5, 0.65, 0.8]
    assert wall_series("20 mm cell (h = 23.7 mm), e_w = 0.65") is None


def test_dilute_calibration_counts_the_stuck_seeds(points, tmp_path):
    base = points[0]
    # three seeds each: at e_w = 0.5 two are stuck (slower than STUCK_DRIFT), at 0.65 none
    seeds = {0.5: (3e-3, 1e-7, -2e-5), 0.65: (2e-3, 3e-3, -2e-3)}
    pts = [replace(base, values={"contacts.wall.restitution": e, "particles.count": 1},
                   seeds=3, seed_drifts=d, drift=float(np.mean(d)), drift_se=1e-4)
           for e, d in seeds.items()]
    png, lines, _ = dilute_calibration(pts, tmp_path, "note")
    assert png.stat().st_size > 10_000
    rows = {line.split("|")[1].strip(): line.split("|")[2] for line in lines
            if line.startswith("| 0.")}
    assert rows["0.5"].strip().endswith("(2/3)") and rows["0.65"].strip().endswith("(0/3)")
    assert rows["0.5"].strip().startswith(mm(np.mean(seeds[0.5])))
