# SPDX-License-Identifier: MIT
"""Fig 6, the drift against the shaking amplitude: under the three readings of Table I
(``fig6``), on a finer grid with longer runs (``fig6_fine``), and where its
maximum lies against the passage width (``fig6_width``) and the drive frequency
(``fig6_frequency``, with fig6_width's 16 mm cell as its 5 Hz row)."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Sequence

import numpy as np

from ..markdown import row, table
from ..plotting import pyplot
from .figures import Check, errorbar, finish, mm
from .readings import STANDARD, STYLE, by_reading, label
from .runs import Point

AMPLITUDE = "drive.amplitude"
FILL = "particles.fill"
WIDTH = "channel.passage_width"
FREQUENCY = "drive.frequency"
NEAR_HALF = 2.5e-3  # [m] "approximately half the width of the passage": within fig6's step
STANDARD_WIDTH = 0.016  # [m] the standard cell's passage (fig6_frequency runs in it)
STEP = 1.25e-3  # [m] fig6_width's amplitude step: where a maximum can be placed


def amplitude(p: Point) -> float:
    """The point's amplitude [m]."""
    return p.values[AMPLITUDE]


def peak(series: Sequence[Point]) -> tuple[float, bool]:
    """(amplitude [m] of the largest drift, whether it is a local maximum: inside the grid,
    not at its first or last amplitude). Between two grid points the largest mean wins; the
    table gives the neighbours' speeds with their errors."""
    series = sorted(series, key=amplitude)
    k = int(np.argmax([p.drift for p in series]))
    return amplitude(series[k]), 0 < k < len(series) - 1


def local_maxima(series: Sequence[Point]) -> list[float]:
    """The amplitudes [m] inside the grid whose mean drift exceeds both neighbours' (the paper's
    "a local maximum"; the tables give the speeds with their errors to judge each)."""
    series = sorted(series, key=amplitude)
    return [amplitude(b) for a, b, c in zip(series, series[1:], series[2:])
            if b.drift > a.drift and b.drift > c.drift]


def grows(series: Sequence[Point]) -> bool:
    """Whether the drift grows systematically with the amplitude up to the sliding threshold:
    each step up in amplitude faster than the last, within 2 standard errors, up to the
    maximum, and that maximum in the upper half of the grid."""
    series = sorted(series, key=amplitude)
    k = int(np.argmax([p.drift for p in series]))
    rising = all(b.drift >= a.drift - 2 * math.hypot(a.drift_se, b.drift_se)
                 for a, b in zip(series[:k], series[1:k + 1]))
    return rising and k >= len(series) // 2


def _series(points: Sequence[Point], key: str, value) -> list[Point]:
    return sorted((p for p in points if p.values[key] == value), key=amplitude)


def figure6(points: list[Point], out: Path, note: str) -> tuple[Path, list[str], list[Check]]:
    """Drift speed against amplitude, one panel per fill, one line per reading."""
    readings = by_reading(points)
    fills = sorted({p.values[FILL] for p in points})
    half = 0.5e3 * points[0].passage_width
    plt = pyplot()
    fig, axes = plt.subplots(1, len(fills), figsize=(5.2 * len(fills), 5.2))
    peaks = {}
    for ax, fill in zip(axes, fills):
        for s, ps in readings.items():
            series = _series(ps, FILL, fill)
            if not series:  # this reading has not run at this fill (yet)
                continue
            errorbar(ax, series, lambda p: 1e3 * amplitude(p), lambda p: p.drift,
                     lambda p: p.drift_se, label=label(s), ls="-", ms=4, **STYLE.get(s, {}))
            peaks[s, fill] = (series, *peak(series))
        ax.axvline(half, ls="--", color="tab:orange", lw=1.5,
                   label=f"paper: a local maximum near w/2 = {half:g} mm")
        ax.axhline(0, color="k", lw=0.6)
        phi = _phi(points, fill)
        ax.set(xlabel="amplitude A [mm]", ylabel="-<v_y> [mm/s]",
               title=f"Fig 6: phi/phi_c = {phi:.3g} (5 Hz)")
    png = finish(fig, axes, note, out / "fig6_drift_vs_amplitude.png")
    amps = sorted({amplitude(p) for p in points})
    lines = ["## Fig 6: drift speed against amplitude (f = 5 Hz)", "", f"{note}. "
             f"Half the passage width: {half:g} mm; above 17.4 mm the plate accelerates faster "
             "than (7/2) mu_s g and the spheres slide.", "",
             "-<v_y> [mm/s] ± se (runs that did their four laps / seeds):", "",
             *table(("phi/phi_c", "A [mm]", *(label(s) for s in readings)), ())]
    for fill in fills:
        for a in amps:
            cells = []
            for s in readings:
                p = next((q for q in peaks.get((s, fill), ((),))[0] if amplitude(q) == a), None)
                cells.append(f"{mm(p.drift)} ± {mm(p.drift_se)} ({p.complete}/{p.seeds})"
                             if p else "")
            lines.append(row((f"{_phi(points, fill):.3g}", f"{1e3 * a:g}", *cells)))
        lines.append(row(("", "maximum at", *(
            (f"**{1e3 * peaks[s, fill][1]:g} mm**" + ("" if peaks[s, fill][2] else
                                                     " (end of the grid)"))
            if (s, fill) in peaks else "not run" for s in readings))))
    checks = []
    ran = [fill for fill in fills if (STANDARD, fill) in peaks]
    if ran:
        for fill in ran:
            series, at, local = peaks[STANDARD, fill]
            checks.append(Check(
                f"Fig 6, phi/phi_c = {series[0].phi:.2g}",
                f"a local maximum near A = w/2 = {half:g} mm (here within "
                f"{1e3 * NEAR_HALF:g} mm, fig6's step)",
                f"maximum at {1e3 * at:g} mm" + ("" if local else " (end of the grid)"),
                bool(local and abs(1e3 * at - half) <= 1e3 * NEAR_HALF),
                "fig6_growing" if grows(series) else "fig6_maximum"))
        growing = [fill for fill in ran if grows(peaks[STANDARD, fill][0])]
        checks.append(Check("Fig 6, growth with A", "only in the cooperative regime does the "
                            "speed grow systematically with the amplitude",
                            "grows at phi/phi_c = " + (", ".join(
                                f"{peaks[STANDARD, f][0][0].phi:.2g}" for f in growing)
                                or "none") + " of " + ", ".join(
                                f"{_phi(points, f):.2g}" for f in ran),
                            [0.08 <= peaks[STANDARD, f][0][0].phi < 0.6 for f in growing]
                            == [True], "fig6_growth"))
    return png, lines, checks


def figure6_fine(points: list[Point], out: Path, note: str) -> tuple[Path, list[str], list]:
    """Fig 6 on a finer amplitude grid with longer runs (spec fig6_fine, the standard): one line
    per fill, half the passage width marked."""
    fills = sorted({p.values[FILL] for p in points})
    half = 0.5e3 * points[0].passage_width
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    lines = ["## Fig 6, finer amplitude grid and longer runs (f = 5 Hz; the standard)", "",
             f"{note}.", "",
             *table(("phi/phi_c", "A [mm]", "-<v_y> [mm/s]", "± se", "runs done 4 laps"), ())]
    for fill in fills:
        series = _series(points, FILL, fill)
        errorbar(ax, series, lambda p: 1e3 * amplitude(p), lambda p: p.drift,
                 lambda p: p.drift_se, label=f"phi/phi_c = {series[0].phi:.3g}", fmt="o-", ms=4)
        lines += [row((f"{p.phi:.3g}", f"{1e3 * amplitude(p):g}", mm(p.drift), mm(p.drift_se),
                       f"{p.complete}/{p.seeds}")) for p in series]
        lines.append(row(("", f"maximum at **{1e3 * peak(series)[0]:g} mm**", "", "", "")))
    ax.axvline(half, ls="--", color="tab:orange", lw=1.5,
               label=f"paper: a local maximum near w/2 = {half:g} mm")
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xlabel="amplitude A [mm]", ylabel="-<v_y> [mm/s]",
           title="Fig 6, finer grid, the standard (5 Hz)")
    return finish(fig, (ax,), note, out / "fig6_fine.png"), lines + [""], []


def figure6_peaks(width: list[Point], frequency: list[Point], out: Path,
                  note: str) -> tuple[Path, list[str], list[Check]]:
    """Where the maximum lies: the drift against amplitude in each passage width (fig6_width)
    and at each frequency (fig6_frequency, its 5 Hz row fig6_width's 16 mm cell), and the
    amplitude of the maximum against w (the paper: w/2) and against f."""
    fills = sorted({p.values[FILL] for p in width})
    widths = sorted({p.values[WIDTH] for p in width})
    by_f = {5.0: [p for p in width if p.values[WIDTH] == STANDARD_WIDTH]}
    for p in frequency:
        by_f.setdefault(p.values[FREQUENCY], []).append(p)
    plt = pyplot()
    fig, axes = plt.subplots(2, len(fills) + 1, figsize=(5.2 * (len(fills) + 1), 9.5))
    cmap = plt.get_cmap("viridis")
    lines = ["## Fig 6: where the maximum lies (standard scene)", "", f"{note}.", "",
             *table(("phi/phi_c", "w [mm]", "f [Hz]", "maximum at A [mm]", "w/2 [mm]",
                     "A f [mm/s]", "A (2 pi f)^2 [m/s^2]", "-<v_y> there [mm/s]",
                     "every local maximum [mm]"), ())]
    at = {}
    for j, fill in enumerate(fills):
        for row_, groups, key in ((0, {w: [p for p in width if p.values[WIDTH] == w]
                                       for w in widths}, "w"),
                                  (1, dict(sorted(by_f.items())), "f")):
            ax = axes[row_, j]
            for k, (v, ps) in enumerate(groups.items()):
                series = _series(ps, FILL, fill)
                if not series:
                    continue
                colour = cmap(k / max(1, len(groups) - 1))
                text = f"w = {1e3 * v:g} mm" if key == "w" else f"f = {v:g} Hz"
                errorbar(ax, series, lambda p: 1e3 * amplitude(p), lambda p: p.drift,
                         lambda p: p.drift_se, label=text, fmt="o-", ms=3, color=colour)
                if key == "w":
                    ax.axvline(0.5e3 * v, color=colour, ls="--", lw=1,
                               label=f"paper: w/2 = {0.5e3 * v:g} mm")
                a, local = peak(series)
                at[key, fill, v] = (a, local, series)
            ax.axhline(0, color="k", lw=0.6)
            ax.set(xlabel="amplitude A [mm]", ylabel="-<v_y> [mm/s]",
                   title=f"phi/phi_c = {_phi(width, fill):.2g}: the passage width (5 Hz)"
                   if key == "w" else f"phi/phi_c = {_phi(width, fill):.2g}: the frequency "
                                      f"(w = {1e3 * STANDARD_WIDTH:g} mm)")
    for row_, key in ((0, "w"), (1, "f")):
        ax = axes[row_, -1]
        for j, fill in enumerate(fills):
            xs = sorted(v for (k, f, v) in at if k == key and f == fill)
            ys = [1e3 * at[key, fill, v][0] for v in xs]
            local = [at[key, fill, v][1] for v in xs]
            shown = [1e3 * v for v in xs] if key == "w" else xs
            ax.plot(shown, ys, "o-", color=f"C{j}", label=f"phi/phi_c = {_phi(width, fill):.2g}")
            ax.plot([x for x, ok in zip(shown, local) if not ok],
                    [y for y, ok in zip(ys, local) if not ok], "x", color="k", ms=8,
                    label="largest at the grid's end (no local maximum)" if j == 0 else
                    "_nolegend_")
        if key == "w":
            w = np.array([1e3 * v for v in widths])
            ax.plot(w, w / 2, color="tab:orange", lw=2, label="paper: A = w/2")
            ax.set(xlabel="passage width w [mm]", ylabel="amplitude of the maximum [mm]",
                   title="the maximum against w (5 Hz)")
        else:
            f = np.array(sorted(by_f))
            ax.axhline(0.5e3 * STANDARD_WIDTH, color="tab:orange", lw=2,
                       label=f"paper: A = w/2 = {0.5e3 * STANDARD_WIDTH:g} mm")
            ax.set(xlabel="frequency f [Hz]", ylabel="amplitude of the maximum [mm]",
                   title=f"the maximum against f (w = {1e3 * STANDARD_WIDTH:g} mm)")
            for j, fill in enumerate(fills):
                if ("f", fill, 5.0) in at:
                    a5 = 1e3 * at["f", fill, 5.0][0]
                    ax.plot(f, a5 * 5.0 / f, ":", color=f"C{j}", lw=1,
                            label=f"fixed A f through 5 Hz ({_phi(width, fill):.2g})")
                    ax.plot(f, a5 * (5.0 / f) ** 2, "-.", color=f"C{j}", lw=1,
                            label=f"fixed A f^2 through 5 Hz ({_phi(width, fill):.2g})")
    for fill in fills:  # each width at 5 Hz, then the other frequencies in the 16 mm cell
        for key, v in [("w", w) for w in widths] + [("f", f) for f in sorted(by_f) if f != 5.0]:
            if (key, fill, v) not in at:
                continue
            a, local, series = at[key, fill, v]
            w, f = (v, 5.0) if key == "w" else (STANDARD_WIDTH, v)
            top = max(series, key=lambda p: p.drift)
            lines.append(row((f"{series[0].phi:.2g}", f"{1e3 * w:g}", f"{f:g}",
                              f"{1e3 * a:g}" + ("" if local else " (grid's end)"),
                              f"{0.5e3 * w:g}", f"{1e3 * a * f:.3g}",
                              f"{a * (2 * math.pi * f) ** 2:.3g}",
                              f"{mm(top.drift)} ± {mm(top.drift_se)}",
                              ", ".join(f"{1e3 * x:g}" for x in local_maxima(series)) or "none")))
    for fill in fills:  # every speed of the width sweep, a column per cell
        series = {w: _series([p for p in width if p.values[WIDTH] == w], FILL, fill)
                  for w in widths}
        amps = sorted({amplitude(p) for ps in series.values() for p in ps})
        cells = {(w, amplitude(p)): p for w, ps in series.items() for p in ps}
        lines += ["", f"-<v_y> [mm/s] ± se at phi/phi_c = {_phi(width, fill):.2g}, 5 Hz ((cap): "
                  "a run stopped before four laps):", "",
                  *table(("A [mm]", *(f"w = {1e3 * w:g} mm (w/2 = {0.5e3 * w:g})"
                                      for w in widths)),
                         ((f"{1e3 * a:g}", *(_speed(cells[w, a]) if (w, a) in cells else ""
                                             for w in widths)) for a in amps))]
    png = finish(fig, axes.ravel(), note, out / "fig6_maximum.png")
    checks = []
    for fill in fills:
        cells = [(v, local_maxima(at["w", fill, v][2])) for v in widths if ("w", fill, v) in at]
        if len(cells) < 2:
            continue
        near = all(any(abs(a - v / 2) <= STEP for a in maxima) for v, maxima in cells)
        checks.append(Check(
            f"Fig 6, the maximum against w (phi/phi_c = {_phi(width, fill):.2g})",
            f"a local maximum at A = w/2 in every cell (here within {1e3 * STEP:g} mm, the "
            "grid's step)", "local maxima at A = " + "; ".join(
                (f"{', '.join(f'{1e3 * a:g}' for a in maxima)} mm" if maxima else "none")
                + f" (w = {1e3 * v:g})"
                for v, maxima in cells), near, "fig6_width"))
    return png, lines + [""], checks


def _speed(p: Point) -> str:
    return (f"{mm(p.drift)} ± {mm(p.drift_se)}"
            + ("" if p.complete == p.seeds else " (cap)"))


def _phi(points: Sequence[Point], fill: float) -> float:
    return next(p.phi for p in points if p.values[FILL] == fill)
