# SPDX-License-Identifier: MIT
"""The accuracy study's report: accuracy.csv (every row) and accuracy.md (how each study was
done, its table, the conclusion and its limits), beside the plot (``plot.py``)."""
from __future__ import annotations

import csv
import math
import multiprocessing
import platform
import subprocess
import time
from dataclasses import asdict, fields
from pathlib import Path
from typing import Sequence

import numba

from ...engine.integrators import METHODS
from ..markdown import table
from ..store import csv_cell
from .analysis import (
    Conclusion,
    Row,
    collision_error,
    conclude,
    drift_chain,
    run_spread,
    seed_correlation,
)
from .cases import (
    COLLISION_SPEEDS,
    DRIFT,
    RESOLVED_SIGMAS,
    TRAJECTORY,
    DriftSetup,
    TrajectorySetup,
    fmt_dt,
)
from .plot import write_plot

# ----------------------------------------------------------------------------- the report

def write_csv(rows: Sequence[Row], path: str | Path) -> Path:
    """Every row, every field (floats as repr, booleans lower case, None empty)."""
    path = Path(path)
    names = [f.name for f in fields(Row)]
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=names, lineterminator="\n")
        writer.writeheader()
        for r in rows:
            writer.writerow({k: csv_cell(v) for k, v in asdict(r).items()})
    return path


def _f(x: float, spec: str = ".3g") -> str:
    return "" if x is None or (isinstance(x, float) and not math.isfinite(x)) else \
        format(x, spec)


def _pct(x: float, digits: int = 1) -> str:
    return "" if not math.isfinite(x) else f"{100 * x:+.{digits}f} %"


def engine_version() -> str:
    """The git commit of the package, and which of its files differ from it ('' without git)."""
    root = Path(__file__).resolve().parents[2]
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True, timeout=10, check=True).stdout
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--",
                                "sawtooth_twin"], capture_output=True, text=True, timeout=10,
                               check=True).stdout.split("\n")
    except (OSError, subprocess.SubprocessError):
        return ""
    changed = sorted(line[3:] for line in dirty if line.strip())
    return f"commit {head.strip()}" + (f" with uncommitted changes to {', '.join(changed)}"
                                       if changed else "")


def write_markdown(rows: Sequence[Row], path: str | Path, *, command: str, wall_time: float,
                   conclusion: Conclusion | None, drift: DriftSetup = DRIFT,
                   trajectory: TrajectorySetup = TRAJECTORY, engine: str | None = None) -> Path:
    """accuracy.md: how each study was done, its table, the conclusion and its limits.
    engine: the code version the rows were measured with (default: :func:`engine_version`)."""
    engine = engine_version() if engine is None else engine

    lines = [
        "# Accuracy: error against run time of each integrator",
        "",
        f"Produced by `{command}` in {wall_time:.0f} s wall on {time.strftime('%Y-%m-%d')} "
        f"({platform.machine()}, {multiprocessing.cpu_count()} cores shared with other jobs, "
        f"Python {platform.python_version()}, numba {numba.__version__}"
        + (f"; engine at {engine} when the run started" if engine else "") + "). Files: "
        "`accuracy.csv` (every row, including each seed of study c), `work_precision.png`. "
        "Wall times are the engine's run only (set-up and compilation excluded), measured "
        "while other processes shared the machine: read them to about +-20 %.",
        "",
    ]
    if conclusion is not None:
        lines += _conclusion_md(conclusion, rows, drift)
    a = [r for r in rows if r.study == "a"]
    if a:
        lines += [
            "## (a) Single collisions",
            "",
            "Head-on sphere-sphere and sphere-wall collisions with the standard scene's "
            f"contact laws at {', '.join(f'{v:g}' for v in COLLISION_SPEEDS)} m/s, against "
            "`sawtooth_twin/engine/contact_reference.py` (scipy DOP853, rtol 1e-12). Error: the "
            "largest relative error of the six; wall time: all six runs (best of 3). The "
            "engine measures a contact's duration in whole steps, so its error is at least of "
            "order dt / t_c.",
            "",
        ]
        table_a = []
        for m in METHODS:
            for dt in sorted({r.dt for r in a if r.method == m}):
                e = next(r for r in a if (r.method, r.dt, r.quantity) == (m, dt, "restitution"))
                d = next(r for r in a if (r.method, r.dt, r.quantity) == (m, dt, "duration"))
                table_a.append((m, fmt_dt(dt), _f(e.error, ".2e"), e.note.split(": ")[-1],
                                _f(d.error, ".2e"), d.note.split(": ")[-1],
                                _f(e.wall_time, ".3g")))
        lines += table(("integrator", "dt [s]", "restitution error", "worst case",
                        "duration error", "worst case", "wall [s]"), table_a) + [""]
    b = [r for r in rows if r.study == "b"]
    if b:
        check = next((r for r in b if r.quantity == "reference_check"), None)
        own = [r for r in b if r.quantity == "reference_own"]
        lines += [
            "## (b) Trajectory of a short dense run",
            "",
            f"{trajectory.count} spheres in {trajectory.cells} cells of the standard channel "
            f"(fill {trajectory.count / (21 * trajectory.cells):.2f}), standard contacts, base "
            f"and drive, started at sites of the dense packing with velocities uniform in a "
            f"disc of {trajectory.speed:g} m/s, rolling, run {trajectory.duration:g} s. Error: "
            f"the largest distance of any sphere from the reference, gear5 at "
            f"{trajectory.reference_dt:g} s, over {trajectory.checkpoints} evenly spaced "
            "checkpoints (each dt is shortened so that the checkpoints fall on whole steps). "
            "The trajectories are chaotic; the run is short enough that the reference "
            "converges: " + (f"gear5 at {fmt_dt(check.dt)} s is {check.error:.2g} m from it"
                             if check else "") + "; " +
            "; ".join(f"{r.method} at the same dt is {r.error:.2g} m from it" for r in own) +
            ". `own` is the distance to the same integrator at the reference dt.",
            "",
        ]
        table_b = []
        for m in METHODS:
            for r in sorted((r for r in b if r.method == m and r.quantity == "position"),
                            key=lambda r: r.dt):
                o = next((x for x in b if x.quantity == "position_own" and
                          (x.method, x.dt) == (m, r.dt)), None)
                table_b.append((m, fmt_dt(r.dt), _f(r.error, ".2e"),
                                "yes" if r.resolved else "no",
                                _f(o.error, ".2e") if o else "(same)", _f(r.wall_time, ".3g")))
        lines += table(("integrator", "dt [s]", "error vs gear5 reference [m]", "resolved",
                        "error vs own [m]", "wall [s]"), table_b) + [""]
    c = [r for r in rows if r.study == "c" and r.quantity == "drift_speed"]
    if c:
        cd = {(r.method, r.dt): r for r in rows if r.study == "c" and
              r.quantity == "contact_duration"}
        ref = next((r for r in c if r.note.startswith("the reference")), c[0])
        spread = run_spread(rows)
        lines += [
            "## (c) Drift speed of the standard scene",
            "",
            f"{drift.seeds} seeds per setting (the same seeds everywhere), each run "
            f"{drift.duration:g} s of which the first {drift.warmup:g} s are left out. Reference: "
            f"{ref.method} at {fmt_dt(ref.dt)} s, drift {1e3 * ref.value:.2f} +- "
            f"{1e3 * ref.reference_stderr:.2f} mm/s. One run's drift scatters by "
            f"{1e3 * spread:.2f} mm/s ({100 * spread / abs(ref.value):.1f}"
            " % of the reference; standard deviation pooled over every finished checked "
            "setting), so a setting's mean has the standard error spread / sqrt(seeds), and a "
            "difference combines the setting's and the reference's; the columns *drift* show "
            "each setting's own scatter over sqrt(seeds) instead. Every setting runs the same "
            "seeds, but after the warm-up the runs are independent: the seed-by-seed "
            f"correlation with the reference averages {seed_correlation(rows):+.2f}. A "
            f"difference within {RESOLVED_SIGMAS:g} standard errors is *not resolved*, not an "
            "error. Settings "
            "past the check's limit ran with the up-front check off "
            "(`Simulator(check=False)`, the run-time guards still on): *unchecked*.",
            "",
        ]
        table_c = []
        for m in METHODS:
            for r in sorted((r for r in c if r.method == m), key=lambda r: r.dt):
                k = cd.get((m, r.dt))
                diff = "reference" if r.note.startswith("the reference") else \
                    (f"{_pct(r.error)} +- {100 * r.error_stderr:.1f} %"
                     if math.isfinite(r.error) else "")
                table_c.append((
                    m, fmt_dt(r.dt), "yes" if r.checked else "**no**", r.runs,
                    f"{_f(1e3 * r.value, '.2f')} +- {_f(1e3 * r.value_stderr, '.2f')}", diff,
                    "" if r.resolved is None else ("yes" if r.resolved else "no"),
                    _f(1e3 * k.value, ".3f") if k else "", _f(r.wall_time, ".3g"),
                    f"{r.status}{(': ' + r.note) if r.note and r.status != 'ok' else ''}"))
        lines += table(("integrator", "dt [s]", "checked", "seeds ok", "drift [mm/s]",
                        "difference", "resolved", "contact duration [ms]", "wall s per sim s",
                        "status"), table_c) + [""]
    Path(path).write_text("\n".join(lines) + "\n")
    return Path(path)


def _conclusion_md(c: Conclusion, rows: Sequence[Row], drift: DriftSetup) -> list[str]:
    trend = "; ".join(f"{_pct(b)} +- {100 * e:.1f} %" for m, (b, e) in c.trend.items()
                      if math.isfinite(b))
    bound = abs(c.error) + RESOLVED_SIGMAS * c.error_stderr
    steps = c.dt / c.baseline[1]
    return [
        "## Conclusion",
        "",
        f"**The cheapest setting that keeps the drift speed within {100 * c.tolerance:g} % of "
        f"the reference, as far as this budget resolves it: {c.method} at dt = "
        f"{fmt_dt(c.dt)} s**, difference {_pct(c.error)} +- {100 * c.error_stderr:.1f} % "
        f"(1 sigma), {c.wall_time:.3g} wall s per simulated second, **{c.speedup:.1f}x faster "
        f"than the paper's {c.baseline[0]} at {fmt_dt(c.baseline[1])} s** "
        f"({c.baseline_wall_time:.3g} s per simulated second, measured in the same study; "
        f"{steps:.3g}x fewer steps, each {c.speedup / steps:.2f}x cheaper). "
        "`sawtooth-twin sweep --fast` uses it (`studies.accuracy.analysis.FAST_INTEGRATOR`).",
        "",
        f"Rule: a difference counts as an error only when it is larger than "
        f"{100 * c.tolerance:g} % *and* resolved (beyond {RESOLVED_SIGMAS:g} standard errors), "
        "at the setting and at every finer dt of the same integrator; only settings the "
        "up-front check accepts are candidates (a sweep refuses the others)"
        + (f"; and a setting's single collisions (study a, at every dt up to the first at or "
           f"above it) must keep their restitution within {100 * c.tolerance:g} %: the "
           "contacts' constants are set from the restitution they give, so a step that bends "
           "it changes the model whether or not the drift resolves the change"
           if c.collisions_checked else
           "; study a did not run, so the single collisions were not checked")
        + ". Accepted: " + ", ".join(f"{m} {fmt_dt(dt)}" for m, dt in c.passing) + ".",
        "",
        f"**What the budget resolves.** With {drift.seeds} seeds x "
        f"{drift.duration - drift.warmup:g} s per setting, "
        f"{RESOLVED_SIGMAS:g} standard errors of a difference are {100 * c.resolution:.1f} % "
        "(median over settings): "
        + (f"the {100 * c.tolerance:g} % criterion can only be checked to that level. "
           f"What is shown: no setting of {c.method} up to {fmt_dt(c.dt)} s differs "
           f"resolvably from the reference, and at {RESOLVED_SIGMAS:g} sigma the chosen "
           f"setting's bias is below |{_pct(c.error)}| + {100 * c.resolution:.1f} % = "
           f"{100 * bound:.1f} %; that it is below {100 * c.tolerance:g} % is not shown."
           if c.resolution > c.tolerance else
           f"the {100 * c.tolerance:g} % criterion is resolved.")
        + (f" A straight line drift(dt) fitted to every checked {c.method} setting "
           f"(a model, not a measurement; it pools their seeds) puts the bias at "
           f"{fmt_dt(c.dt)} s at {trend}." if trend else ""),
        "",
    ] + _limits_md(c, rows)


def _limits_md(c: Conclusion, rows: Sequence[Row]) -> list[str]:
    """What else the data say about the limits of the study (all from the rows)."""
    out = ["**Also measured.**", ""]
    cd = [r for r in rows if r.study == "c" and r.quantity == "contact_duration" and r.checked
          and r.status == "ok" and math.isfinite(r.error)]
    if cd:
        worst = max(cd, key=lambda r: abs(r.error))
        out.append(f"- Mean sphere-sphere contact duration: every checked setting within "
                   f"{_pct(worst.error, 2)} +- {100 * worst.error_stderr:.2f} % of the "
                   f"reference's {1e3 * worst.reference:.2f} ms (largest: {worst.method} at "
                   f"{fmt_dt(worst.dt)} s).")
    for r in rows:
        if r.study == "c" and r.quantity == "drift_speed" and not r.checked:
            out.append(f"- Past the check, {r.method} at {fmt_dt(r.dt)} s: " + (
                f"drift {_pct(r.error)} +- {100 * r.error_stderr:.1f} %"
                + (" (resolved)" if r.resolved else " (not resolved)")
                if math.isfinite(r.error) else "no seed finished")
                + ("" if r.status == "ok" else
                   f"; {r.status} ({r.note.split(';')[0].split(' (')[0]})") + ".")
    a = [r for r in rows if r.study == "a" and r.quantity == "restitution" and
         r.method == c.method and math.isfinite(r.error)]
    if a:
        top = max(a, key=lambda r: r.dt)
        out.append(f"- Single collisions with {c.method} at its largest dt there "
                   f"({fmt_dt(top.dt)} s): restitution off by {100 * top.error:.2g} % "
                   f"({top.note.split(': ')[-1]}).")
    drift = [r for r in rows if r.study == "c" and r.quantity == "drift_speed"]
    for r in [r for m in sorted({r.method for r in drift}) for r in drift_chain(drift, m)]:
        if (r.method, r.dt) not in c.passing and c.collisions_checked:
            e = collision_error(rows, r.method, r.dt)
            if not e <= c.tolerance:
                out.append(f"- {r.method} at {fmt_dt(r.dt)} s keeps the drift "
                           f"({_pct(r.error)} +- {100 * r.error_stderr:.1f} %) but not its "
                           "collisions: restitution off by "
                           + (f"{100 * e:.2g} %" if math.isfinite(e) else
                              "an unmeasured amount (study a did not reach this dt)")
                           + "; not a candidate.")
    out.append("")
    return out


def write_report(rows: Sequence[Row], folder: str | Path, *, command: str,
                 wall_time: float, drift: DriftSetup = DRIFT,
                 trajectory: TrajectorySetup = TRAJECTORY,
                 engine: str | None = None) -> tuple[Path, Path, Path]:
    """Write accuracy.csv, accuracy.md and work_precision.png into ``folder``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    conclusion = conclude(rows)
    return (write_csv(rows, folder / "accuracy.csv"),
            write_markdown(rows, folder / "accuracy.md", command=command, wall_time=wall_time,
                           conclusion=conclusion, drift=drift, trajectory=trajectory,
                           engine=engine),
            write_plot(rows, folder / "work_precision.png"))


def read_csv(path: str | Path) -> list[Row]:
    """Rows written by :func:`write_csv`."""
    types = {f.name: f.type for f in fields(Row)}
    out = []
    with open(path, newline="") as fh:
        for rec in csv.DictReader(fh):
            kw = {}
            for k, v in rec.items():
                t = types[k]
                if "float" in t:
                    kw[k] = float(v) if v != "" else math.nan
                elif t.startswith("bool"):
                    kw[k] = None if v == "" else v == "true"
                elif "int" in t:
                    kw[k] = None if v == "" else int(v)
                else:
                    kw[k] = v
            out.append(Row(**kw))
    return out
