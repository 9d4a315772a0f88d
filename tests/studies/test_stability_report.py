# SPDX-License-Identifier: MIT
"""The stability report: each outcome is classified correctly, a hang is killed, nothing is NaN."""
from __future__ import annotations

import csv
import math
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.engine.geometry import channel_geometry
from sawtooth_twin.engine.limits import max_stable_dt
from sawtooth_twin.studies.spec import apply_changes
from sawtooth_twin.studies.stability import (
    CASES,
    OUTCOMES,
    Result,
    max_overlaps,
    run_case,
    run_guarded,
    standard_scene,
    write_report,
)
from tests.support import scene_dict

BY_NAME = {c.name: c for c in CASES}
CASE_SHORT = replace(BY_NAME["touching_head_on"], duration=0.01)
NUMBERS = ("dt", "sim_time", "max_overlap_pair", "max_overlap_wall", "max_speed",
           "drift_speed", "drift_stderr", "wall_time")


def no_nan(r: Result) -> None:
    for name in NUMBERS:
        value = getattr(r, name)
        assert value is None or math.isfinite(value), (r.case, name, value)


def test_the_table_covers_the_issue():
    names = [c.name for c in CASES]
    assert len(set(names)) == len(names)
    assert all(c.expected in OUTCOMES for c in CASES)
    changes = [c.changes for c in CASES]
    assert any(ch.get("contacts.particle.k_n") == 1e9 for ch in changes)
    assert any(ch.get("drive.amplitude", 0) >= 0.03 and ch.get("drive.frequency", 0) >= 30
               for ch in changes)
    assert any(ch.get("contacts.wall.restitution") == 1.0 for ch in changes)
    assert any(ch.get("particles.fill") == 1.0 for ch in changes)
    assert {1.0, 1.05} <= {c.dt_factor for c in CASES}
    assert any(ch.get("particles.count") == 1 for ch in changes)


def test_real_steel_at_paper_dt_is_refused_naming_the_largest_dt():
    r = run_guarded(BY_NAME["steel_paper_dt"], timeout=120)
    # the case's changes on the standard scene, as a user would write them: a wall given by
    # restitution keeps its e (its gamma_n is solved again for the stiffer contact)
    steel = Scene.from_dict(apply_changes(standard_scene(), BY_NAME["steel_paper_dt"].changes))
    assert steel.wall_contacts.k_n == 1e9 and steel.wall_contacts.restitution == 0.65
    assert r.outcome == "refused" and "largest dt" in r.message
    assert f"{max_stable_dt(steel):.3g} s" in r.message
    no_nan(r)


def test_overfilled_is_refused_with_the_scene_error():
    r = run_guarded(BY_NAME["overfilled_fill"], timeout=120)
    assert r.outcome == "refused" and r.message.startswith("SceneError")
    assert "particles.fill = 1.05" in r.message and "(0.0, 1.0]" in r.message


def test_a_guard_trip_during_the_run_is_diverged_with_time_and_particle():
    r = run_guarded(BY_NAME["guards_without_check"], timeout=120)
    assert r.outcome == "diverged" and "particle" in r.message
    assert 0 < r.sim_time < BY_NAME["guards_without_check"].duration
    assert f"t = {r.sim_time:.6g} s" in r.message
    no_nan(r)


def test_a_short_run_ran_with_a_finite_summary():
    case = replace(BY_NAME["touching_head_on"], duration=0.05)
    r = run_guarded(case, timeout=120)
    assert r.outcome == "ran", r.message
    no_nan(r)
    assert r.sim_time == pytest.approx(0.05) and r.energy_finite
    assert 0 < r.max_overlap_pair < 0.25  # they start touching and close in: some overlap
    assert r.spheres == 2


def test_a_case_past_its_limit_is_killed_as_a_hang():
    r = run_guarded(replace(BY_NAME["standard"], duration=1e4), timeout=6)
    assert r.outcome == "hang" and "killed" in r.message
    no_nan(r)


class Broken(Simulator):
    """A run that raises what no engine code raises."""

    def run(self, seconds, **kw):
        raise ZeroDivisionError("injected")


class SilentNaN(Simulator):
    """A run that leaves a NaN after its last chunk, where no guard looks again."""

    def run(self, seconds, **kw):
        super().run(seconds, **kw)
        if self.time >= CASE_SHORT.duration - 0.5 * self.dt:
            self.state.trans[1, 0, 0] = np.nan


def test_anything_else_is_failed_not_hidden():
    """Faults injected into the engine: an unexpected exception, and a NaN no guard caught."""
    r = run_case(CASE_SHORT, standard_scene(), make_simulator=Broken)
    assert r.outcome == "failed" and r.message.startswith("ZeroDivisionError: injected")
    r = run_case(CASE_SHORT, standard_scene(), make_simulator=SilentNaN)
    assert r.outcome == "failed" and "NaN" in r.message


def test_overlaps_against_hand_geometry():
    """Across the periodic seam, and against a flat wall of a straight channel."""
    R, d, W = 0.006, 0.012, 0.05
    scene = Scene.from_dict(scene_dict(particles={"positions": [[0.0, 0.01]]},
                                       contacts={"particle": {"k_n": 1e4},
                                                 "wall": {"k_n": 1e4}},
                                       channel={"shape": "straight", "width": W,
                                                "length": 0.1}))
    geom = channel_geometry(scene.channel, R)
    pos = np.array([[0.0, 0.001], [0.0, 0.1 - 0.009],  # 10 mm apart through the seam
                    [W / 2 - 0.8 * R, 0.05]])           # 0.2 R into the right wall
    fake = SimpleNamespace(positions=pos, scene=scene, geometry=geom)
    pair, wall = max_overlaps(fake)
    assert pair == pytest.approx(0.002 / d, rel=1e-9)
    assert wall == pytest.approx(0.2 * R / d, rel=1e-9)


def test_the_written_table_reads_back(tmp_path):
    results = [Result("a", "asked a", "ran", "ran", "fine | ok", spheres=3, dt=1e-5,
                      sim_time=0.5, max_speed=0.25, energy_finite=True, wall_time=1.5),
               Result("b", "asked b", "refused", "refused", "no", wall_time=0.5)]
    csv_path, md_path = write_report(results, tmp_path, command="cmd", wall_time=2.0)
    with open(csv_path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["case"], r["outcome"], r["message"]) for r in rows] == \
        [("a", "ran", "fine | ok"), ("b", "refused", "no")]
    assert float(rows[0]["dt"]) == 1e-5 and rows[1]["dt"] == ""
    table = [line for line in md_path.read_text().splitlines() if line.startswith("| `")]
    assert len(table) == 2 and all(line.count(" | ") == 8 for line in table)  # escaped '|'
