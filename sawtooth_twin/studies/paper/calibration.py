# SPDX-License-Identifier: MIT
"""The figures that calibrate and check the twin rather than reproduce the paper: the dilute
drift without damping, Table I read literally in two cells, the dilute drift against the wall
restitution (the standard), Fig 2 for each calibration candidate (the wall calibration ran
on reading (b), table1_wall_decade), and the figures' integrator against the paper's (the
standard)."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Mapping

from ..markdown import row, table
from ..plotting import pyplot
from .figures import Check, errorbar, finish, mark_regimes, mm
from .fits import DILUTE_END, JAMMING_START, PAPER_EXPONENT, Regimes
from .readings import STYLE, by_reading, label
from .runs import Point

UNDAMPED = "no_damping"


def undamped(points: list[Point], out: Path, note: str) -> tuple[Path, list[str], list[Check]]:
    """The dilute drift under each reading of Table I and without contact damping (scene
    no_damping): the paper's "a finite drift remains" without dissipation."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    readings = by_reading(points)
    lines = ["## Dilute regime without dissipation (A = 7.5 mm, f = 5 Hz)", "", f"{note}.", "",
             *table(("spheres", "phi/phi_c", "scene", "-<v_y> [mm/s]", "± se",
                     "wall collisions"), ())]
    for s, ps in readings.items():
        series = sorted(ps, key=lambda p: p.phi)
        errorbar(ax, series, lambda p: p.phi, lambda p: p.drift, lambda p: p.drift_se,
                 label=label(s), ls="-", ms=4, **STYLE.get(s, {}))
        lines += [row((p.spheres, f"{p.phi:.3g}", label(s), mm(p.drift), mm(p.drift_se),
                       int(p.gamma_counts.sum()))) for p in series]
    ax.axhline(0, color="tab:orange", lw=1.5, label="no drift (the paper: a finite drift "
               "remains without damping)")
    ax.set(xscale="log", xlabel="phi / phi_c", ylabel="-<v_y> [mm/s]",
           title="Dilute drift with and without damping (5 Hz, 7.5 mm)")
    png = finish(fig, (ax,), note, out / "undamped_dilute.png")
    free = readings.get(UNDAMPED, [])
    checks = [Check("No damping", "a finite dilute drift remains with gamma_n = gamma_nw = 0 "
                    "(here: above 2 se at every fill)",
                    f"{mm(min(p.drift for p in free))}-{mm(max(p.drift for p in free))} mm/s "
                    f"at {len(free)} dilute fills", all(p.drift > 2 * p.drift_se for p in free),
                    "undamped")] if free else []
    return png, lines + [""], checks


def calibration(points: list[Point], out: Path, note: str) -> tuple[Path, list[str], list]:
    """Dilute drift against the sphere count for each calibrated passage width."""
    widths = sorted({p.values["channel.passage_width"] for p in points})
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    lines = ["## Table I read literally: the dilute drift in the two cells holding 21 spheres "
             "(A = 7.5 mm, f = 5 Hz, 100-300 s)", "",
             *table(("w [mm]", "h [mm]", "spheres", "-<v_y> [mm/s]", "± se",
                     "wall collisions per sphere and second"), ())]
    for w in widths:
        series = sorted((p for p in points if p.values["channel.passage_width"] == w),
                        key=lambda p: p.spheres)
        h = series[0].values["channel.depth"]
        errorbar(ax, series, lambda p: p.spheres, lambda p: p.drift, lambda p: p.drift_se,
                 label=f"w = {w * 1e3:g} mm, h = {h * 1e3:g} mm", fmt="o-", ms=4)
        lines += [row((f"{w * 1e3:g}", f"{h * 1e3:g}", p.spheres, mm(p.drift),
                       mm(p.drift_se), f"{p.wall_rate:.3g}")) for p in series]
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xscale="log", xlabel="spheres in the 10-cell channel (210 = full)",
           ylabel="-<v_y> [mm/s]", title="Table I literally: dilute drift in two cells")
    return finish(fig, (ax,), note, out / "calibrate_width.png"), lines + [""], []


STUCK_DRIFT = 1e-4  # [m/s]: a run slower than this moved under half a cell (78 mm) in 300 s


def dilute_calibration(points: list[Point], out: Path, note: str
                       ) -> tuple[Path, list[str], list]:
    """The dilute drift against the wall restitution, one line per sphere count, each seed
    shown; a seed below STUCK_DRIFT counts as stuck in a wall orbit."""
    counts = sorted({p.values["particles.count"] for p in points})
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    by_e: dict[float, dict[int, Point]] = {}
    for c in counts:
        series = sorted((p for p in points if p.values["particles.count"] == c),
                        key=lambda p: p.values["contacts.wall.restitution"])
        e = [p.values["contacts.wall.restitution"] for p in series]
        bars = errorbar(ax, series, lambda p: p.values["contacts.wall.restitution"],
                        lambda p: p.drift, lambda p: p.drift_se,
                        label=f"{c} sphere{'s' * (c > 1)} (phi/phi_c = {series[0].phi:.3g})",
                        fmt="o-", ms=4)
        for x, p in zip(e, series):
            ax.plot([x] * len(p.seed_drifts), [1e3 * d for d in p.seed_drifts], ".",
                    color=bars[0].get_color(), alpha=0.5, ms=3)
            by_e.setdefault(x, {})[c] = p
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xlabel="wall restitution e_w at 0.1 m/s", ylabel="-<v_y> [mm/s]",
           title="Dilute drift against e_w (16 mm cell; dots: seeds)")
    ax.plot([], [], ".", color="grey", alpha=0.5, ms=3, label="one seed")
    png = finish(fig, (ax,), note, out / "calibrate_dilute.png")
    lines = ["## The dilute drift against the wall restitution (16 mm cell, A = 7.5 mm, "
             "f = 5 Hz)", "",
             f"-<v_y> [mm/s] ± se over seeds; in brackets the seeds slower than "
             f"{mm(STUCK_DRIFT)} mm/s (stuck in a wall orbit)", "",
             *table(("e_w", *(f"{c} sphere{'s' * (c > 1)}" for c in counts)), ())]
    for x in sorted(by_e):
        cells = []
        for c in counts:
            p = by_e[x].get(c)
            if p is None:
                cells.append("")
                continue
            stuck = sum(abs(d) < STUCK_DRIFT for d in p.seed_drifts)
            cells.append(f"{mm(p.drift)} ± {mm(p.drift_se)} ({stuck}/{p.seeds})")
        lines.append(row((f"{x:g}", *cells)))
    return png, lines + [""], []


def figure2_calibration(series: Mapping[str, list[Point]], out: Path,
                        note: str) -> tuple[Path, list[str], list]:
    """Fig 2 for each calibration candidate (CALIBRATION: name -> points), and Fig 2's three
    numbers against the wall restitution e_w, for Table I's spheres (what the calibration of
    reading (b) rests on) and for the standard's."""
    regimes = {name: Regimes.of(points) for name, points in series.items()}
    walls: dict[str, list[tuple[float, str]]] = {}
    for name in series:
        if (w := wall_series(name)) is not None:
            walls.setdefault(w[0], []).append((w[1], name))
    plt = pyplot()
    fig, axes = plt.subplots(1, 5, figsize=(22, 4.4))
    panel = {WALL_SERIES[0]: axes[0], WALL_SERIES[1]: axes[1]}
    for name, points in series.items():
        w = wall_series(name)
        ax = panel[w[0]] if w is not None else axes[2]
        pos = sorted((p for p in points if p.drift > 0), key=lambda p: p.phi)
        errorbar(ax, pos, lambda p: p.phi, lambda p: p.drift, lambda p: p.drift_se,
                 label=name, fmt="o-", ms=3)
    for ax, title in zip(axes[:3], (f"e_w (16 mm cell, {WALL_SERIES[0]})",
                                    f"e_w (16 mm cell, {WALL_SERIES[1]})",
                                    "the cell and the spheres, at e_w = 0.65")):
        ax.set(xscale="log", yscale="log", xlabel="phi / phi_c", ylabel="-<v_y> [mm/s]",
               title=f"Fig 2 against {title}")
        mark_regimes(ax)
    for k, (which, pts) in enumerate((w, sorted(walls[w])) for w in WALL_SERIES if w in walls):
        es = [e for e, _ in pts]
        r = [regimes[name] for _, name in pts]
        ls = "-" if k == 0 else "--"
        axes[3].errorbar(es, [x.dilute_slope for x in r], [x.dilute_slope_se for x in r],
                         fmt="o" + ls, capsize=2, color="C0", label=f"dilute slope, {which}")
        axes[3].errorbar(es, [x.exponent for x in r], [x.exponent_se for x in r], fmt="s" + ls,
                         capsize=2, color="C1", label=f"cooperative exponent, {which}")
        axes[4].plot(es, [x.max_phi for x in r], "o" + ls, color="C0", label=which)
    b, db = PAPER_EXPONENT
    axes[3].axhspan(b - db, b + db, color="tab:orange", alpha=0.3,
                    label=f"paper: cooperative exponent {b:g} ± {db:g}")
    axes[3].axhspan(-db, db, color="grey", alpha=0.25, label=f"paper: dilute plateau (0 ± {db:g})")
    axes[3].set(xlabel="wall restitution e_w at 0.1 m/s", ylabel="exponent",
                title="Fig 2's exponents against e_w")
    axes[4].axhspan(0.5, 0.7, color="tab:orange", alpha=0.3, label="paper: near 0.6")
    axes[4].set(xlabel="wall restitution e_w at 0.1 m/s", ylabel="phi / phi_c of the maximum",
                title="Fig 2's maximum against e_w", ylim=(0, 1.05))
    png = finish(fig, axes, note, out / "fig2_calibration.png")
    lines = ["## Calibration: Fig 2 for each candidate reading of Table I", "",
             "Dilute slope: exponent of -<v_y> against phi/phi_c below "
             f"{DILUTE_END}; cooperative exponent: {DILUTE_END} to {JAMMING_START} (paper: "
             f"flat, and {PAPER_EXPONENT[0]:g} ± {PAPER_EXPONENT[1]:g}).", "",
             "Both fitted as the paper fits (a straight line on the log-log plot, every fill "
             "alike); the weighted cooperative exponent weights each fill by its error bar.", "",
             *table(("candidate", "dilute slope", "-<v_y> of 1 sphere [mm/s]",
                     "cooperative exponent", "weighted", "maximum at phi/phi_c",
                     "-<v_y> at the maximum [mm/s]"), ())]
    for name, points in series.items():
        x = regimes[name]
        one = min(points, key=lambda p: p.spheres)
        lines.append(row((name, f"{x.dilute_slope:.2f} ± {x.dilute_slope_se:.2f}",
                          f"{mm(one.drift)} ± {mm(one.drift_se)}",
                          f"{x.exponent:.2f} ± {x.exponent_se:.2f}",
                          f"{x.weighted_exponent:.2f} ± {x.weighted_exponent_se:.2f}",
                          f"{x.max_phi:.3g}", mm(x.max_drift))))
    return png, lines + [""], []


# The two wall series of the calibration figure, by the spheres they have
WALL_SERIES = ("Table I's spheres", "the standard's spheres")


def wall_series(label: str) -> tuple[str, float] | None:
    """(series, wall restitution) of a CALIBRATION label of an e_w series: 'e_w = 0.5, ...'
    (Table I's spheres) or "the standard's spheres, e_w = 0.5..." ; None for the others."""
    parts = [p.strip() for p in label.split(",")]
    if parts[0].startswith("e_w ="):
        return WALL_SERIES[0], float(parts[0].split("=")[1])
    if parts[0] == WALL_SERIES[1] and len(parts) > 1 and parts[1].startswith("e_w ="):
        return WALL_SERIES[1], float(parts[1].split("=")[1].split(":")[0])
    return None


def integrator_check(gear5: list[Point], verlet: list[Point]) -> list[str]:
    """The figures' fast integrator against the paper's, fill by fill (no plot)."""
    lines = ["## The figures' integrator (verlet, 2e-4 s) against the paper's (gear5, 1e-5 s)",
             "", "On the standard scene; five fills of Fig 2, 150 s each (the first 10 s left "
             "out), four seeds.", "",
             *table(("spheres", "-<v_y> gear5 [mm/s]", "verlet", "difference / se",
                     "collision duration gear5 [ms]", "verlet"), ())]
    by = {p.values["particles.count"]: p for p in verlet}
    for g in sorted(gear5, key=lambda p: p.spheres):
        v = by.get(g.values["particles.count"])
        if v is None:
            continue
        z = (v.drift - g.drift) / math.hypot(v.drift_se, g.drift_se)
        lines.append(row((g.spheres, f"{mm(g.drift)} ± {mm(g.drift_se)}",
                          f"{mm(v.drift)} ± {mm(v.drift_se)}", f"{z:+.2f}",
                          f"{g.contact_duration * 1e3:.4g}", f"{v.contact_duration * 1e3:.4g}")))
    return lines + [""]
