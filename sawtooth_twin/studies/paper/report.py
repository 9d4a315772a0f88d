# SPDX-License-Identifier: MIT
"""``sawtooth-twin figures``: every figure whose sweep CSV exists, drawn, and ``summary.md``,
which opens with the table of the paper's claims against the standard scene (``verdict.py``).

PLOTS names each figure's spec (and CSV stem), the keys its seeds are pooled over and its
drawing function; CALIBRATION the runs of each calibration candidate's Fig 2. Every drawing
function takes the pooled points, the output folder and the note on its runs (seeds, run
length, error bars: ``readings.run_note`` of its spec) and returns its PNG, its lines of
summary.md and its checks of the paper's claims. A missing CSV is reported in summary.md and
its figure skipped.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

from ..spec import SCENE_AXIS, find_spec, load_spec
from .amplitude import figure6, figure6_fine, figure6_peaks
from .calibration import (
    calibration,
    dilute_calibration,
    figure2_calibration,
    integrator_check,
    undamped,
)
from .figures import Check
from .fill import figure2, figure2_ghosts, figure8
from .readings import STANDARD, run_note
from .runs import Run, load_runs, pool
from .shift import figure7, figure7_ghosts
from .verdict import verdict_table
from .walls import figure4, figure5, figure5_wall

PLOTS: Mapping[str, tuple[str, Sequence[str], Callable]] = {
    # figure: (spec and CSV stem, pooled keys, drawing function)
    "fig2": ("fig2", (SCENE_AXIS, "particles.count"), figure2),
    "fig8": ("fig2", (SCENE_AXIS, "particles.count"), figure8),
    "fig4": ("fig4", (SCENE_AXIS, "channel.alpha_deg"), figure4),
    "fig5": ("fig5", (SCENE_AXIS, "particles.fill"), figure5),
    "fig6": ("fig6", (SCENE_AXIS, "particles.fill", "drive.amplitude"), figure6),
    "fig6_fine": ("fig6_fine", ("particles.fill", "drive.amplitude"), figure6_fine),
    "fig7": ("fig7", (SCENE_AXIS, "channel.shift", "particles.count"), figure7),
    "undamped": ("undamped", (SCENE_AXIS, "particles.count"), undamped),
    "calibrate_width": ("calibrate_width", ("channel.passage_width", "channel.depth",
                                            "particles.count"),
                        calibration),
    "calibrate_dilute": ("calibrate_dilute", ("contacts.wall.restitution", "particles.count"),
                         dilute_calibration),
}
# Fig 6's maximum: the amplitude sweeps of the passage width and (optional) of the frequency
PEAKS = (("fig6_width", ("channel.passage_width", "particles.fill", "drive.amplitude")),
         ("fig6_frequency", ("drive.frequency", "particles.fill", "drive.amplitude")))
# Fig 2 of each calibration candidate: label -> (CSV stem, {swept key: value} selecting its runs).
# Labels starting "e_w = " form the wall series of Table I's spheres, labels starting "the
# standard's spheres, e_w = " that of the standard's (both in the 16 mm cell; calibration.py).
CALIBRATION: Mapping[str, tuple[str, Mapping[str, Any]]] = {
    "e_w = 0.09, Table I literally (a)": ("fig2", {SCENE_AXIS: "paper_table1"}),
    "e_w = 0.3": ("calibrate_restitution", {"contacts.wall.restitution": 0.3}),
    "e_w = 0.5": ("calibrate_restitution", {"contacts.wall.restitution": 0.5}),
    "e_w = 0.65, the wall a decade lower (b)": ("fig2", {SCENE_AXIS: "table1_wall_decade"}),
    "e_w = 0.8": ("calibrate_restitution", {"contacts.wall.restitution": 0.8}),
    "20 mm cell (h = 23.7 mm), e_w = 0.65": ("calibrate_others",
                                             {"channel.passage_width": 0.020}),
    "spheres e = 0.9 at 0.1 m/s, e_w = 0.65": ("calibrate_others",
                                               {"channel.passage_width": 0.016}),
    "the standard's spheres, e_w = 0.3": ("fig2_wall", {"contacts.wall.restitution": 0.3}),
    "the standard's spheres, e_w = 0.5": ("fig2_wall", {"contacts.wall.restitution": 0.5}),
    "the standard's spheres, e_w = 0.65: the standard (c), gamma_n = 500 1/s (e = 0.89)":
        ("fig2", {SCENE_AXIS: "standard"}),
    "the standard's spheres, e_w = 0.8": ("fig2_wall", {"contacts.wall.restitution": 0.8}),
    "20 mm cell, Table I literally (the standard before the wall's calibration)":
        ("fig2_w20_table1", {}),
}
FIGURES = (*PLOTS, "fig5_wall", "fig7_ghosts", "fig2_ghosts", "fig6_maximum", "fig2_calibration",
           "integrator_check")
INTRO = ("Written by `sawtooth-twin figures` from the sweep CSVs in this folder; -<v_y> is the "
         "drift towards -y (the paper's direction), mean over seeds ± its standard error across "
         "seeds. The three readings of Table I: (a) `paper_table1`, Table I literally; (b) "
         "`table1_wall_decade`, the wall's damping a decade lower; (c) `standard`, both a decade "
         "lower (README.md, \"Three readings\"). Open markers in the plots: some runs of that "
         "point stopped at their cap before four laps.")


def make_figures(data: str | Path, out: str | Path | None = None, *,
                 only: Sequence[str] | None = None) -> tuple[list[Path], list[str]]:
    """Every figure whose CSV is in ``data`` (``<spec>.csv``): the PNGs written to ``out``
    (default: ``data``) and the lines of summary.md."""
    data = Path(data)
    out = Path(out) if out is not None else data
    out.mkdir(parents=True, exist_ok=True)
    pngs, lines, checks = [], [], []
    cache: dict[str, tuple[list[Run], int]] = {}

    def drawn(png: Path, part: list[str], found: list, stems: Sequence[str]) -> None:
        pngs.append(png)
        checks.extend(found)
        runs = [r for stem in dict.fromkeys(stems) for r in _cached(cache, stem, data)[0]]
        failed = sum(_cached(cache, stem, data)[1] for stem in dict.fromkeys(stems))
        wall = sum(r.number("wall_time") + r.number("setup_time") for r in runs)
        csvs = ", ".join(f"{s}.csv" for s in dict.fromkeys(stems))
        lines.extend(part + [f"- {len(runs)} runs ok, {failed} not ok; {wall / 60:.3g} min of "
                             f"run time (one core) in {csvs}; plot: [{png.name}]({png.name})",
                             ""])

    for name in [n for n in (only or PLOTS) if n in PLOTS]:
        stem, keys, draw = PLOTS[name]
        if not (data / f"{stem}.csv").exists():
            lines += [_missing(name, stem, data), ""]
            continue
        points = pool(_cached(cache, stem, data)[0], keys)
        drawn(*draw(points, out, _note(stem, cache, data)), (stem,))
        if SCENE_AXIS in keys and not any(p.values[SCENE_AXIS] == STANDARD for p in points):
            checks.append(Check(name.replace("fig", "Fig "), "(every claim of the figure)",
                                f"no run of the standard in {stem}.csv yet", False, "not_run"))
    if (only is None or "fig5_wall" in only) and all(
            (data / f"{s}.csv").exists() for s in ("fig5_wall", "fig5")):
        ghosts = pool(_cached(cache, "fig5_ghosts", data)[0], ("particles.fill",)) \
            if (data / "fig5_ghosts.csv").exists() else None
        drawn(*figure5_wall(pool(_cached(cache, "fig5_wall", data)[0],
                                 ("contacts.wall.restitution", "particles.fill")),
                            pool(_cached(cache, "fig5", data)[0], PLOTS["fig5"][1]), out,
                            _note("fig5_wall", cache, data), ghosts),
              ("fig5_wall", "fig5_ghosts") if ghosts else ("fig5_wall",))
    if (only is None or "fig7_ghosts" in only) and all(
            (data / f"{s}.csv").exists() for s in ("fig7_ghosts", "fig7")):
        drawn(*figure7_ghosts(pool(_cached(cache, "fig7_ghosts", data)[0], ("particles.count",)),
                              pool(_cached(cache, "fig7", data)[0], PLOTS["fig7"][1]),
                              load_spec(find_spec("fig7_ghosts")).fixed["channel.shift"], out,
                              _note("fig7_ghosts", cache, data)), ("fig7_ghosts",))
    if (only is None or "fig2_ghosts" in only) and all(
            (data / f"{s}.csv").exists() for s in ("fig2_ghosts", "fig2")):
        drawn(*figure2_ghosts(pool(_cached(cache, "fig2_ghosts", data)[0], ("particles.count",)),
                              pool(_cached(cache, "fig2", data)[0], PLOTS["fig2"][1]), out,
                              _note("fig2_ghosts", cache, data)), ("fig2_ghosts",))
    if only is None or "fig6_maximum" in only:  # the frequency sweep is optional
        (w, wk), (f, fk) = PEAKS
        stems = [s for s in (w, f) if (data / f"{s}.csv").exists()]
        missing = [_missing("fig6_maximum", s, data) for s in (w, f) if s not in stems]
        lines += missing + [""] * bool(missing)
        if w in stems:
            drawn(*figure6_peaks(pool(_cached(cache, w, data)[0], wk),
                                 pool(_cached(cache, f, data)[0], fk) if f in stems else [],
                                 out, _note(w, cache, data)), stems)
    ran = {label: c for label, c in CALIBRATION.items() if (data / f"{c[0]}.csv").exists()}
    if (only is None or "fig2_calibration" in only) and ran:
        series = {label: pool([r for r in _cached(cache, stem, data)[0]
                               if all(r.values[k] == v for k, v in select.items())],
                              ("particles.count",))
                  for label, (stem, select) in ran.items()}
        series = {label: points for label, points in series.items() if points}  # not yet run
        note = "; ".join(dict.fromkeys(f"{stem}: {_note(stem, cache, data)}"
                                       for stem, _ in ran.values()))
        png, part, _ = figure2_calibration(series, out, note)
        pngs.append(png)
        lines += part + [f"- plot: [{png.name}]({png.name})", ""]
    runs = [data / f"integrator_check_{m}.csv" for m in ("gear5", "verlet")]
    if (only is None or "integrator_check" in only) and all(c.exists() for c in runs):
        gear5, verlet = (pool(load_runs("integrator_check", c)[0], ("particles.count",))
                         for c in runs)
        lines += integrator_check(gear5, verlet)
    text = ["# The paper's figures: the twin's numbers", "", INTRO, "",
            *verdict_table(checks), "", *lines]
    (out / "summary.md").write_text("\n".join(text))
    return pngs, text


def _note(stem: str, cache: dict, data: Path) -> str:
    """run_note of the stem's spec, with the seeds its CSV holds (a sweep not yet finished may
    hold fewer than its spec names)."""
    runs = _cached(cache, stem, data)[0] if (data / f"{stem}.csv").exists() else []
    return run_note(load_spec(find_spec(stem)), sorted({r.seed for r in runs}) or None)


def _missing(name: str, stem: str, data: Path) -> str:
    return (f"## {name}: no {stem}.csv (run `sawtooth-twin sweep {stem} --out "
            f"{data / f'{stem}.csv'}`)")


def _cached(cache: dict, stem: str, data: Path) -> tuple[list[Run], int]:
    if stem not in cache:
        cache[stem] = load_runs(stem, data / f"{stem}.csv")
    return cache[stem]
