# SPDX-License-Identifier: MIT
"""Fig 7: one side wall shifted by d/L against the other, under the three readings of Table I:
the drift against the fill for each shift, and the gain of the largest shift over none."""
from __future__ import annotations

import math
from pathlib import Path

from ..markdown import row, table
from ..plotting import pyplot
from .figures import Check, errorbar, finish, mark_regimes, mm, pm
from .fits import line_fit
from .readings import STANDARD, STYLE, by_reading, label, tag
from .runs import Point

SHIFT = "channel.shift"
COUNT = "particles.count"
TENFOLD = 10.0  # "a more than tenfold increase in drift velocity" (the paper's conclusion)
FLAT = 0.05  # |exponent over the fills| that counts as no dilute/cooperative distinction:
#              the paper's exponent error


def figure7(points: list[Point], out: Path, note: str) -> tuple[Path, list[str], list[Check]]:
    """Drift against phi/phi_c for each d/L (a panel per reading), and the gain of the
    largest d/L over d/L = 0 against the fill for every reading, the paper's tenfold marked."""
    readings = by_reading(points)
    shifts = sorted({p.values[SHIFT] for p in points})
    plt = pyplot()
    fig, axes = plt.subplots(1, len(readings) + 1, figsize=(5.2 * (len(readings) + 1), 5.2))
    table_by = {}
    for ax, (s, ps) in zip(axes, readings.items()):
        by_shift = {}
        for k, d in enumerate(shifts):
            series = sorted((p for p in ps if p.values[SHIFT] == d), key=lambda p: p.phi)
            errorbar(ax, [p for p in series if p.drift > 0], lambda p: p.phi, lambda p: p.drift,
                     lambda p: p.drift_se, label=f"d/L = {d:g}", fmt="o-", ms=3,
                     color=plt.get_cmap("viridis")(k / max(1, len(shifts) - 1)))
            by_shift[d] = {p.values[COUNT]: p for p in series}
        table_by[s] = by_shift
        ax.set(xscale="log", yscale="log", xlabel="phi / phi_c", ylabel="-<v_y> [mm/s]",
               title=f"Fig 7, {label(s)}")
        mark_regimes(ax)
    gain_ax = axes[-1]
    for s, by_shift in table_by.items():
        gains = _gains(by_shift, shifts)
        gain_ax.errorbar([g[0] for g in gains], [g[1] for g in gains], [g[2] for g in gains],
                         capsize=2, ls="-", ms=4, label=tag(s), **STYLE.get(s, {}))
    gain_ax.axhline(TENFOLD, color="tab:orange", lw=2, label="paper: more than tenfold")
    gain_ax.set(xscale="log", xlabel="phi / phi_c",
                ylabel=f"-<v_y> at d/L = {shifts[-1]:g} / at d/L = {shifts[0]:g}",
                title="the gain of the shifted walls", ylim=(0, None))
    png = finish(fig, axes, note, out / "fig7_drift_vs_shift.png")
    lines = ["## Fig 7: drift speed against wall shift d/L (A = 7.5 mm, f = 5 Hz)", "",
             f"{note}.", ""]
    for s, by_shift in table_by.items():
        counts = sorted({c for t in by_shift.values() for c in t})
        lines += [f"{label(s)}: -<v_y> [mm/s] ± se by sphere count and d/L; gain: d/L = "
                  f"{shifts[-1]:g} over d/L = {shifts[0]:g} (± se)", "",
                  *table(("spheres", *(f"d/L = {d:g}" for d in shifts), "gain"), ())]
        gains = {round(g[0], 9): g for g in _gains(by_shift, shifts)}
        for c in counts:
            cells = [f"{mm(by_shift[d][c].drift)} ± {mm(by_shift[d][c].drift_se)}"
                     + ("" if by_shift[d][c].complete == by_shift[d][c].seeds else " (cap)")
                     if c in by_shift[d] else "" for d in shifts]
            g = gains.get(round(by_shift[shifts[0]][c].phi, 9)) if c in by_shift[shifts[0]] \
                else None
            lines.append(row((c, *cells, pm(g[1], g[2], 1) if g else "n/a")))
        lines += ["", "- exponent of -<v_y> against phi/phi_c over all fills: " + "; ".join(
            f"d/L = {d:g}: {pm(*line_fit(list(by_shift[d].values()), 0.0, math.inf))}"
            for d in shifts), ""]
    checks = []
    if STANDARD in table_by:
        by_shift = table_by[STANDARD]
        gains = _gains(by_shift, shifts)
        b, b_se = line_fit(list(by_shift[shifts[-1]].values()), 0.0, math.inf)
        checks = [
            Check("Fig 7, gain", "d/L -> 0.5 raises the drift more than tenfold (dilute and "
                  "cooperative fills)", f"{min(g[1] for g in gains):.1f}x to "
                  f"{max(g[1] for g in gains):.1f}x at phi/phi_c = {gains[0][0]:.2g}-"
                  f"{gains[-1][0]:.2g}", all(g[1] > TENFOLD for g in gains), "fig7_gain"),
            Check("Fig 7, regimes", f"no dilute/cooperative distinction at d/L = 0.5 (here: "
                  f"|exponent over the fills| <= {FLAT:g})", f"exponent {pm(b, b_se)}",
                  abs(b) <= FLAT, "fig7_flat")]
    return png, lines, checks


def _gains(by_shift: dict, shifts: list) -> list[tuple[float, float, float]]:
    """[(phi, gain, se)] of the largest shift over none, for every count both have."""
    base, top = by_shift[shifts[0]], by_shift[shifts[-1]]
    out = []
    for c in sorted(set(base) & set(top)):
        a, b = base[c], top[c]
        if a.drift > 0:
            g = b.drift / a.drift
            out.append((a.phi, g, g * math.hypot(a.drift_se / a.drift, b.drift_se / b.drift)))
    return out


def figure7_ghosts(ghosts: list[Point], fig7: list[Point], shift: float, out: Path,
                   note: str) -> tuple[Path, list[str], list[Check]]:
    """The standard's drift at d/L = ``shift`` (fig7_ghosts' shift) against the fill with and
    without sphere-sphere contacts (fig7_ghosts: the spheres pass through each other): what
    makes the shifted channel's drift still grow with the fill."""
    ghosts = sorted(ghosts, key=lambda p: p.phi)
    real = sorted((p for p in by_reading(fig7).get(STANDARD, []) if p.values[SHIFT] == shift),
                  key=lambda p: p.phi)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    for ps, text, st in ((real, label(STANDARD), STYLE[STANDARD]),
                         (ghosts, "(c) without sphere-sphere contacts",
                          {"color": "tab:purple", "marker": "D"})):
        errorbar(ax, ps, lambda p: p.phi, lambda p: p.drift, lambda p: p.drift_se,
                 label=text, ls="-", ms=4, **st)
    ax.set(xscale="log", xlabel="phi / phi_c", ylabel="-<v_y> [mm/s]", ylim=(0, None),
           title=f"Fig 7 at d/L = {shift:g} with and without collisions between spheres")
    mark_regimes(ax)
    png = finish(fig, (ax,), note, out / "fig7_ghosts.png")
    cells = {p.spheres: p for p in real}
    b_real, se_real = line_fit(real, 0.0, math.inf)
    b_ghost, se_ghost = line_fit(ghosts, 0.0, math.inf)
    lines = [f"## Fig 7 at d/L = {shift:g} with and without sphere-sphere contacts (standard "
             "scene)", "", f"{note}.", "",
             *table(("spheres", "phi/phi_c", "-<v_y> [mm/s]", "without contacts [mm/s]"),
                    ((g.spheres, f"{g.phi:.3g}",
                      f"{mm(cells[g.spheres].drift)} ± {mm(cells[g.spheres].drift_se)}"
                      if g.spheres in cells else "", f"{mm(g.drift)} ± {mm(g.drift_se)}")
                     for g in ghosts)), "",
             f"- exponent over all fills: {pm(b_real, se_real)} with the contacts, "
             f"{pm(b_ghost, se_ghost)} without", ""]
    return png, lines, []
