# SPDX-License-Identifier: MIT
"""The figures against the fill, under the three readings of Table I (``readings.py``): Fig 2
(the drift speed, its regimes and local exponents) and Fig 8 (the collision duration) with the
kinetic energy the paper argues from. Each draws its PNG and returns the lines of summary.md
and the :class:`~.figures.Check` rows of the paper's claims."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Sequence

import numpy as np

from ..markdown import row, table
from ..plotting import pyplot
from .figures import Check, errorbar, finish, mark_regimes, mm, neighbour_exponents, pm
from .fits import DILUTE_END, JAMMING_START, PAPER_EXPONENT, Regimes, line_fit
from .readings import STANDARD, STYLE, by_reading, label, tag
from .runs import Point

PLATEAU = PAPER_EXPONENT[1]  # |dilute slope| the paper's "independent of phi" allows: its
#                              own exponent error
MAX_NEAR = (0.5, 0.7)  # phi/phi_c the maximum "near 0.6" may sit at: 0.6's grid neighbours
DOUBLING = 2.0  # Fig 8: the mean collision duration "doubles in the jamming regime"
KE_DROP = (0.25, 0.05)  # the kinetic energy "decreases only by about 25 %" (about: +- 5 points)
HERTZ_SPEED_EXPONENT = -0.2  # a Hertz contact lasts ~ v^(-1/5) (the paper's ref. schwager:98)


def _sorted(points: Sequence[Point]) -> list[Point]:
    return sorted(points, key=lambda p: p.phi)


def figure2(points: list[Point], out: Path, note: str) -> tuple[Path, list[str], list[Check]]:
    """Drift speed against phi/phi_c for each reading: the three regimes, the cooperative
    exponent as the paper fits it, the local exponent along the curve, the maximum."""
    readings = {s: _sorted(ps) for s, ps in by_reading(points).items()}
    regimes = {s: Regimes.of(ps) for s, ps in readings.items()}
    plt = pyplot()
    fig, (ax, loc, lin) = plt.subplots(1, 3, figsize=(17, 5.2))
    for s, ps in readings.items():
        st = STYLE.get(s, {})
        errorbar(ax, [p for p in ps if p.drift > 0], lambda p: p.phi, lambda p: p.drift,
                 lambda p: p.drift_se, label=label(s), ls="-", ms=4, **st)
        errorbar(lin, ps, lambda p: p.phi, lambda p: p.drift, lambda p: p.drift_se,
                 label=tag(s), ls="-", ms=4, **st)
        ex = neighbour_exponents(ps)
        loc.errorbar([e[0] for e in ex], [e[1] for e in ex], [e[2] for e in ex], capsize=2,
                     ls="-", ms=4, label=tag(s), **st)
    std = readings.get(STANDARD)
    if std:  # the paper's exponent as a band through the standard's cooperative points
        coop = [p for p in std if DILUTE_END <= p.phi <= JAMMING_START and p.drift > 0]
        xs = np.geomspace(DILUTE_END, JAMMING_START, 20)
        mid = math.sqrt(DILUTE_END * JAMMING_START)
        at = 1e3 * math.exp(np.mean(np.log([p.drift for p in coop])))
        b, db = PAPER_EXPONENT
        ax.fill_between(xs, at * (xs / mid) ** (b - db), at * (xs / mid) ** (b + db),
                        color="tab:orange", alpha=0.3,
                        label=f"paper: (phi/phi_c)^({b:g} ± {db:g}), through (c)'s points")
    b, db = PAPER_EXPONENT
    loc.fill_between([DILUTE_END, JAMMING_START], b - db, b + db, color="tab:orange", alpha=0.3,
                     label=f"paper: cooperative exponent {b:g} ± {db:g}")
    loc.fill_between([min(p.phi for p in points), DILUTE_END], -PLATEAU, PLATEAU, color="grey",
                     alpha=0.25, label=f"paper: dilute plateau (slope 0 ± {PLATEAU:g})")
    loc.axhline(0, color="k", lw=0.6)
    lin.axhline(0, color="k", lw=0.6)
    ax.set(xscale="log", yscale="log", xlabel="phi / phi_c", ylabel="drift speed -<v_y> [mm/s]",
           title="Fig 2: drift speed against fill (5 Hz, 7.5 mm)")
    loc.set(xscale="log", xlabel="phi / phi_c", ylabel="d log v / d log phi",
            title="local exponent between neighbouring fills", ylim=(-3, 4))
    lin.set(xscale="log", xlabel="phi / phi_c", ylabel="-<v_y> [mm/s]",
            title="linear speed axis (sign visible)")
    for a in (ax, loc, lin):
        mark_regimes(a, label=a is ax)
    png = finish(fig, (ax, loc, lin), note, out / "fig2_drift_vs_fill.png")
    lines = ["## Fig 2: drift speed against phi/phi_c (A = 7.5 mm, f = 5 Hz)", "",
             f"{note}.", "",
             "Fitted as the paper fits (a straight line on the log-log plot, every fill alike); "
             "weighted: each fill by its error bar. Local exponents: the same line fit over "
             "part of the cooperative range.", "",
             *table(("reading", f"dilute slope (paper: flat, here |slope| <= {PLATEAU:g})",
                     f"cooperative exponent (paper: {b:g} ± {db:g})", "weighted",
                     f"local {DILUTE_END:g}-0.25", f"local 0.25-{JAMMING_START:g}",
                     "maximum at phi/phi_c (paper: near 0.6)", "-<v_y> there [mm/s]"),
                    ((label(s), pm(r.dilute_slope, r.dilute_slope_se),
                      pm(r.exponent, r.exponent_se),
                      pm(r.weighted_exponent, r.weighted_exponent_se),
                      pm(*line_fit(readings[s], DILUTE_END, 0.25)),
                      pm(*line_fit(readings[s], 0.25, JAMMING_START)),
                      f"{r.max_phi:.3g}", mm(r.max_drift)) for s, r in regimes.items())), "",
             "-<v_y> [mm/s] ± se (runs that did their four laps / seeds):", "",
             *_by_fill_table(readings), ""]
    checks = []
    if std:
        r = regimes[STANDARD]
        checks = [
            Check("Fig 2, dilute regime", f"speed independent of the fill (|slope| <= {PLATEAU:g},"
                  " the paper's exponent error)", f"slope {pm(r.dilute_slope, r.dilute_slope_se)}",
                  abs(r.dilute_slope) <= PLATEAU, "fig2_dilute"),
            Check("Fig 2, cooperative regime", f"exponent {b:g} ± {db:g}",
                  f"{pm(r.exponent, r.exponent_se)} (line fit as the paper's)",
                  abs(r.exponent - b) <= db, "fig2_exponent"),
            Check("Fig 2, maximum", "near phi/phi_c = 0.6 (here: 0.5-0.7)",
                  f"at {r.max_phi:.3g} ({mm(r.max_drift)} mm/s)",
                  MAX_NEAR[0] <= r.max_phi <= MAX_NEAR[1], "fig2_maximum")]
    return png, lines, checks


def _by_fill_table(readings: dict[str, list[Point]]) -> list[str]:
    """phi/phi_c, spheres, then each reading's -<v_y> ± se (laps done / seeds)."""
    fills = sorted({(round(p.phi, 6), p.spheres) for ps in readings.values() for p in ps})
    cells = {(s, p.spheres): p for s, ps in readings.items() for p in ps}
    lines = table(("phi/phi_c", "spheres", *(label(s) for s in readings)), ())
    for phi, n in fills:
        lines.append(row((f"{phi:.3g}", n, *(
            f"{mm(cells[s, n].drift)} ± {mm(cells[s, n].drift_se)} "
            f"({cells[s, n].complete}/{cells[s, n].seeds})" if (s, n) in cells else ""
            for s in readings))))
    return lines


def figure8(points: list[Point], out: Path, note: str) -> tuple[Path, list[str], list[Check]]:
    """The mean sphere-sphere collision duration against phi/phi_c for each reading (the paper:
    it doubles in the jamming regime), and the kinetic energy per sphere over its value at the
    drift maximum (the paper: it falls only about 25 % there, too little to explain the
    doubling through a Hertz contact's v^(-1/5))."""
    readings = {s: _sorted(ps) for s, ps in by_reading(points).items()}
    plt = pyplot()
    fig, (ax, kax) = plt.subplots(1, 2, figsize=(13, 5.2))
    summary = {}
    for s, ps in readings.items():
        st = STYLE.get(s, {})
        timed = [p for p in ps if math.isfinite(p.contact_duration)]
        errorbar(ax, timed, lambda p: p.phi, lambda p: p.contact_duration,
                 lambda p: p.contact_duration_se, label=label(s), ls="-", ms=4, **st)
        base = float(np.mean([p.contact_duration for p in timed
                              if DILUTE_END <= p.phi < JAMMING_START]))
        ax.axhline(1e3 * DOUBLING * base, color=st.get("color"), ls=":", lw=1,
                   label=f"paper: twice {tag(s)}'s cooperative mean ({1e3 * base:.3g} ms)")
        top = max(ps, key=lambda p: p.drift)
        energy = [p for p in ps if math.isfinite(p.kinetic_energy)]
        if energy and math.isfinite(top.kinetic_energy):
            kax.errorbar([p.phi for p in energy],
                         [p.kinetic_energy / top.kinetic_energy for p in energy],
                         [p.kinetic_energy_se / top.kinetic_energy for p in energy], capsize=2,
                         ls="-", ms=4, label=f"{tag(s)} (over its value at {top.phi:.3g})", **st)
        summary[s] = (timed, base, top)
    drop, about = KE_DROP
    kax.fill_between([JAMMING_START, 1.0], 1 - drop - about, 1 - drop + about,
                     color="tab:orange", alpha=0.3,
                     label=f"paper: about {100 * drop:.0f} % lower in the jamming regime")
    ax.set(xscale="log", xlabel="phi / phi_c", ylabel="mean collision duration [ms]",
           title="Fig 8: sphere-sphere collision duration (5 Hz, 7.5 mm)")
    kax.set(xscale="log", xlabel="phi / phi_c",
            ylabel="kinetic energy per sphere / its value at the drift maximum",
            title="translational kinetic energy per sphere (container frame)")
    for a in (ax, kax):
        mark_regimes(a, label=a is ax)
    png = finish(fig, (ax, kax), note, out / "fig8_collision_duration.png")
    lines = ["## Fig 8: mean collision duration and kinetic energy against phi/phi_c", "",
             f"{note}. Collision: a sphere-sphere contact, from its first step in contact to "
             "its first step apart. Kinetic energy: translational, per sphere, in the "
             "container frame, averaged over the run after the warm-up.", "",
             *table(("phi/phi_c", "spheres", *(f"{tag(s)} duration [ms]" for s in readings),
                     *(f"{tag(s)} kinetic energy [uJ]" for s in readings)), ()),
             *_duration_rows(readings), "",
             *table(("reading", "cooperative mean [ms]", "largest in the jamming regime",
                     "first fill at 2x", "kinetic energy there / at the drift maximum",
                     "duration that energy alone implies (Hertz, v^-1/5)"),
                    (_duration_summary(s, *summary[s]) for s in readings)), ""]
    checks = []
    if STANDARD in summary:
        timed, base, top = summary[STANDARD]
        peak = max((p for p in timed if p.phi >= JAMMING_START), key=lambda p: p.contact_duration)
        jam = [p for p in readings[STANDARD] if p.phi >= JAMMING_START + 0.1
               and math.isfinite(p.kinetic_energy)]
        falls = [1 - p.kinetic_energy / top.kinetic_energy for p in jam]
        checks = [
            Check("Fig 8", f"the mean collision duration doubles in the jamming regime "
                  f"(reaches {DOUBLING:g}x)",
                  f"{peak.contact_duration / base:.2f}x at {peak.phi:.3g}",
                  peak.contact_duration / base >= DOUBLING, "fig8"),
            Check("Fig 8, kinetic energy", f"only about {100 * drop:.0f} % lower in the jamming "
                  f"regime (here {100 * (drop - about):.0f}-{100 * (drop + about):.0f} %)",
                  f"{100 * min(falls):.0f} to {100 * max(falls):.0f} % lower at "
                  f"{jam[0].phi:.2g}-{jam[-1].phi:.2g} than at {top.phi:.3g}" if falls else "n/a",
                  bool(falls) and all(abs(f - drop) <= about for f in falls), "kinetic_energy")]
    return png, lines, checks


def _duration_rows(readings: dict[str, list[Point]]) -> list[str]:
    fills = sorted({(round(p.phi, 6), p.spheres) for ps in readings.values() for p in ps})
    cells = {(s, p.spheres): p for s, ps in readings.items() for p in ps}

    def cell(s, n, value):
        return value(cells[s, n]) if (s, n) in cells else ""
    return [row((f"{phi:.3g}", n,
                 *(cell(s, n, lambda p: f"{1e3 * p.contact_duration:.3g}") for s in readings),
                 *(cell(s, n, lambda p: f"{1e6 * p.kinetic_energy:.3g}") for s in readings)))
            for phi, n in fills]


def _duration_summary(s: str, timed: list[Point], base: float, top: Point) -> tuple:
    jam = [p for p in timed if p.phi >= JAMMING_START]
    peak = max(jam, key=lambda p: p.contact_duration) if jam else None
    first = next((p for p in jam if p.contact_duration >= DOUBLING * base), None)
    if peak is None:
        return (label(s), f"{1e3 * base:.3g}", "n/a", "n/a", "n/a", "n/a")
    ratio = peak.kinetic_energy / top.kinetic_energy
    return (label(s), f"{1e3 * base:.3g}",
            f"{1e3 * peak.contact_duration:.3g} ms at {peak.phi:.3g} "
            f"({peak.contact_duration / base:.2f}x)",
            f"{first.phi:.3g}" if first else "none",
            f"{ratio:.2f} at {peak.phi:.3g}" if math.isfinite(ratio) else "n/a",
            f"{ratio ** (HERTZ_SPEED_EXPONENT / 2):.3f}x" if math.isfinite(ratio) else "n/a")


def figure2_ghosts(ghosts: list[Point], fig2: list[Point], out: Path,
                   note: str) -> tuple[Path, list[str], list[Check]]:
    """The standard's dilute drift with and without sphere-sphere contacts (fig2_ghosts: the
    spheres pass through each other), and how often a sphere meets another in fig2's runs: what
    makes the dilute drift grow with the fill."""
    ghosts = _sorted(ghosts)
    real = [p for p in _sorted(by_reading(fig2).get(STANDARD, []))
            if p.phi <= ghosts[-1].phi * (1 + 1e-9)]
    plt = pyplot()
    fig, (ax, rate) = plt.subplots(1, 2, figsize=(13, 5.2))
    for ps, text, st in ((real, label(STANDARD), STYLE[STANDARD]),
                         (ghosts, "(c) without sphere-sphere contacts", {"color": "tab:purple",
                                                                         "marker": "D"})):
        errorbar(ax, ps, lambda p: p.phi, lambda p: p.drift, lambda p: p.drift_se,
                 label=text, ls="-", ms=4, **st)
    ax.hlines(1e3 * np.mean([p.drift for p in ghosts]), ghosts[0].phi, DILUTE_END,
              color="tab:orange", lw=2, label="paper: flat below 0.08 (drawn at the mean "
                                              "without contacts)")
    rate.plot([p.phi for p in real], [p.pair_rate for p in real], "o-", color="k",
              label="sphere-sphere collisions per sphere and second")
    rate.plot([p.phi for p in real], [p.wall_rate for p in real], "s--", color="tab:blue",
              label="side-wall collisions per sphere and second")
    ax.set(xscale="log", xlabel="phi / phi_c", ylabel="-<v_y> [mm/s]",
           title="the dilute drift with and without collisions between spheres (5 Hz, 7.5 mm)")
    rate.set(xscale="log", yscale="log", xlabel="phi / phi_c", ylabel="collisions [1/s]",
             title="how often a sphere collides, in fig2's standard runs")
    for a in (ax, rate):
        mark_regimes(a, label=a is ax)
    png = finish(fig, (ax, rate), note, out / "fig2_ghosts.png")
    b_real, se_real = line_fit(real, 0.0, DILUTE_END)
    b_ghost, se_ghost = line_fit(ghosts, 0.0, DILUTE_END)
    cells = {p.spheres: p for p in real}
    lines = ["## Fig 2's dilute regime with and without sphere-sphere contacts (standard scene)",
             "", f"{note}.", "",
             *table(("spheres", "phi/phi_c", "-<v_y> [mm/s]", "without contacts [mm/s]",
                     "sphere-sphere collisions per sphere and second", "side-wall ones"),
                    ((g.spheres, f"{g.phi:.3g}",
                      f"{mm(cells[g.spheres].drift)} ± {mm(cells[g.spheres].drift_se)}"
                      if g.spheres in cells else "", f"{mm(g.drift)} ± {mm(g.drift_se)}",
                      f"{cells[g.spheres].pair_rate:.3g}" if g.spheres in cells else "",
                      f"{cells[g.spheres].wall_rate:.3g}" if g.spheres in cells else "")
                     for g in ghosts)), "",
             f"- dilute slope (below {DILUTE_END:g}): {pm(b_real, se_real)} with the contacts, "
             f"{pm(b_ghost, se_ghost)} without", ""]
    return png, lines, []
