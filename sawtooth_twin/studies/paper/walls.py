# SPDX-License-Identifier: MIT
"""The side-wall figures under the three readings of Table I: Fig 4 (the drift against the
tooth asymmetry alpha) and Fig 5 (the direction a sphere leaves a side wall in, on the paper's
signed 0-360 deg scale with its caption's window, and the share moving with the drift), and
Fig 5's share against the wall's restitution (fig5_wall)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ...engine.geometry import FACES
from ...engine.observables import GAMMA_WINDOW, SIGNED_GAMMA_BINS
from ..markdown import table
from ..plotting import pyplot
from ..spec import scene_data
from .figures import Check, errorbar, finish, mm, pct
from .readings import STANDARD, STYLE, by_reading, label, tag
from .runs import Point

# Fig 5: the share of post-collision angles above 90 deg the paper states (its text), and how
# close counts as agreeing: the paper gives whole percents (and "more than" 60 %)
PAPER_GAMMA_OVER_90 = {0.047: (0.60, "more than 60 %"), 0.476: (0.58, "58 %"),
                       0.857: (0.49, "49 %")}
SHARE_TOLERANCE = 0.01  # its last digit
SYMMETRIC_DRIFT = 0.02  # Fig 4: at alpha = beta the drift "goes to zero": within 2 standard
#                         errors of 0, or under 2 % of the sawtooth's (alpha = 0)
FACE_DEFINITION = ("the face a side-wall contact ended on is that of the wall item (segment or "
                   "vertex) with the largest overlap in the contact's last step in contact; "
                   "corner: that step overlapped both faces of one pocket (the engine never "
                   "feels a corner vertex from inside the channel)")


def figure4(points: list[Point], out: Path, note: str) -> tuple[Path, list[str], list[Check]]:
    """Drift speed against the short-face angle alpha (6.4 Hz) for each reading."""
    readings = {s: sorted(ps, key=lambda p: p.values["channel.alpha_deg"])
                for s, ps in by_reading(points).items()}
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    for s, ps in readings.items():
        errorbar(ax, ps, lambda p: p.values["channel.alpha_deg"], lambda p: p.drift,
                 lambda p: p.drift_se, label=label(s), ls="-", ms=4, **STYLE.get(s, {}))
    ax.axhline(0, color="tab:orange", lw=1.5, label="paper: the drift goes to zero as the teeth "
               "become symmetric")
    ax.axvline(72, ls="--", color="grey", lw=0.8, label="alpha = beta = 72 deg: symmetric teeth")
    ax.set(xlabel="alpha [deg]", ylabel="-<v_y> [mm/s]",
           title="Fig 4: drift speed against tooth asymmetry (6.4 Hz, 7.5 mm, phi/phi_c = 0.476)")
    png = finish(fig, (ax,), note, out / "fig4_drift_vs_alpha.png")
    alphas = sorted({p.values["channel.alpha_deg"] for p in points})
    cells = {(s, p.values["channel.alpha_deg"]): p for s, ps in readings.items() for p in ps}
    lines = ["## Fig 4: drift speed against alpha (A = 7.5 mm, f = 6.4 Hz)", "", f"{note}.", "",
             "-<v_y> [mm/s] ± se; the fill is set from each cell's own capacity (phi/phi_c = "
             "0.476):", "",
             *table(("alpha [deg]", "spheres", *(label(s) for s in readings)),
                    ((f"{a:g}", next(p.spheres for (s, x), p in cells.items() if x == a),
                      *(f"{mm(cells[s, a].drift)} ± {mm(cells[s, a].drift_se)}"
                        if (s, a) in cells else "" for s in readings)) for a in alphas)), ""]
    checks = []
    if STANDARD in readings:
        saw, sym = readings[STANDARD][0], readings[STANDARD][-1]
        gone = abs(sym.drift) <= max(2 * sym.drift_se, SYMMETRIC_DRIFT * saw.drift)
        checks = [Check("Fig 4", "the drift goes to zero as the teeth become symmetric (here: "
                        f"within 2 se of 0, or under {100 * SYMMETRIC_DRIFT:g} % of alpha = 0)",
                        f"{mm(saw.drift)} mm/s at alpha = 0, {mm(sym.drift)} ± "
                        f"{mm(sym.drift_se)} at {sym.values['channel.alpha_deg']:g} deg",
                        gone, "fig4")]
    return png, lines, checks


def _paper(phi: float) -> tuple[float, str]:
    return PAPER_GAMMA_OVER_90[min(PAPER_GAMMA_OVER_90, key=lambda x: abs(x - phi))]


def _agrees(share: float, phi: float) -> bool:
    value, text = _paper(phi)
    return share > value if text.startswith("more") else abs(share - value) <= SHARE_TOLERANCE


def figure5(points: list[Point], out: Path, note: str) -> tuple[Path, list[str], list[Check]]:
    """P(gamma) on the signed scale for each fill and reading, the caption's window shaded, and
    the share moving with the drift (gamma > 90 deg on the folded scale: v_y < 0; inside the
    window on the signed one) beside the paper's."""
    readings = {s: sorted(ps, key=lambda p: p.phi) for s, ps in by_reading(points).items()}
    fills = sorted({p.values["particles.fill"] for p in points})
    centres = 0.5 * (SIGNED_GAMMA_BINS[1:] + SIGNED_GAMMA_BINS[:-1])
    plt = pyplot()
    fig, axes = plt.subplots(1, len(fills) + 1, figsize=(5 * (len(fills) + 1), 5.2))
    lo, hi = GAMMA_WINDOW
    for ax, fill in zip(axes, fills):
        for s, ps in readings.items():
            p = next((q for q in ps if q.values["particles.fill"] == fill), None)
            if p is None or p.signed_counts is None:
                continue
            density = p.signed_counts / (p.signed_counts.sum() * np.diff(SIGNED_GAMMA_BINS))
            ax.step(centres, density, where="mid", color=STYLE.get(s, {}).get("color"),
                    label=f"{tag(s)}: {pct(p.gamma_in_window)} in the window")
        phi = readings[next(iter(readings))][fills.index(fill)].phi
        ax.axvspan(lo, hi, color="tab:orange", alpha=0.2,
                   label=f"caption: {lo:g}-{hi:g} deg go with the drift")
        ax.set(xlabel="gamma [deg] (0: +y, 90: away from the wall, 180: with the drift)",
               ylabel="P(gamma) [1/deg]", xlim=(0, 360), xticks=range(0, 361, 45),
               title=f"phi/phi_c = {phi:.3g} (paper: {_paper(phi)[1]} above 90 deg)")
    bars = axes[-1]
    width = 0.8 / (2 * len(readings))
    for k, (s, ps) in enumerate(readings.items()):
        xs = np.arange(len(ps))
        for j, (what, get, hatch) in enumerate((
                ("v_y < 0", lambda p: (p.gamma_over_90, p.gamma_over_90_se), None),
                ("in the window", lambda p: (p.gamma_in_window, p.gamma_in_window_se), "//"))):
            y = np.array([get(p) for p in ps])
            bars.bar(xs + (2 * k + j - len(readings) + 0.5) * width, 100 * y[:, 0], width,
                     yerr=100 * np.nan_to_num(y[:, 1]), capsize=2, hatch=hatch,
                     color=STYLE.get(s, {}).get("color"), alpha=0.8 if j == 0 else 0.45,
                     label=f"{tag(s)} {what}")
        faces = np.array([(p.faces_over_90, p.faces_over_90_se) for p in ps])
        if np.isfinite(faces[:, 0]).any():
            bars.errorbar(xs + (2 * k - len(readings) + 0.5) * width, 100 * faces[:, 0],
                          100 * np.nan_to_num(faces[:, 1]), fmt="D", ms=4, color="black",
                          capsize=2, label="v_y < 0, the teeth's faces only (tips left out)"
                          if k == 0 else "_nolegend_")
    for i, p in enumerate(readings[next(iter(readings))]):
        bars.hlines(100 * _paper(p.phi)[0], i - 0.45, i + 0.45, color="tab:orange", lw=2.5,
                    label="paper" if i == 0 else "_nolegend_")
    bars.set_xticks(range(len(fills)), [f"{p.phi:.3g}" for p in readings[next(iter(readings))]])
    bars.set(xlabel="phi / phi_c", ylabel="share moving with the drift [%]", ylim=(0, 100),
             title="moving with the drift: v_y < 0, and in the window")
    png = finish(fig, axes, note, out / "fig5_gamma_distribution.png")
    lines = ["## Fig 5: post-collision angle gamma (A = 7.5 mm, f = 6.4 Hz)", "", f"{note}.", "",
             f"gamma: the direction a sphere leaves a side wall in, from +y (against the "
             f"drift) turning towards the inside of the channel: {lo:g}-{hi:g} deg is the "
             "caption's window (leaving a long face along the drift); on the folded scale "
             "gamma > 90 deg is v_y < 0.", "",
             *table(("phi/phi_c", "reading", "wall collisions", "v_y < 0 (gamma > 90 deg)",
                     f"in {lo:g}-{hi:g} deg", "v_y < 0, faces only (tips left out)",
                     "paper (> 90 deg)"),
                    ((f"{p.phi:.3g}", label(s), int(p.gamma_counts.sum()),
                      f"{pct(p.gamma_over_90)} ± {pct(p.gamma_over_90_se)}",
                      f"{pct(p.gamma_in_window)} ± {pct(p.gamma_in_window_se)}",
                      f"{pct(p.faces_over_90)} ± {pct(p.faces_over_90_se)}",
                      _paper(p.phi)[1])
                     for fill in fills for s, ps in readings.items() for p in ps
                     if p.values["particles.fill"] == fill)), ""]
    std = readings.get(STANDARD, [])
    faced = [p for p in std if p.faces is not None]
    if faced:
        faces = [f for f in FACES if any(p.faces[f].count for p in faced)]
        lines += [f"The standard by the face each contact ended on ({FACE_DEFINITION}):", "",
                  *table(("phi/phi_c", "face", "wall collisions", "of all", "above 90 deg"),
                         ((f"{p.phi:.3g}", f, p.faces[f].count, pct(p.faces[f].fraction),
                           pct(p.faces[f].over_90)) for p in faced for f in faces)), ""]
    checks = [Check(f"Fig 5, phi/phi_c = {p.phi:.3g}", f"{_paper(p.phi)[1]} above 90 deg "
                    f"(here within {100 * SHARE_TOLERANCE:g} point, its last digit)",
                    f"{pct(p.gamma_over_90)} (v_y < 0), {pct(p.gamma_in_window)} in "
                    f"{lo:g}-{hi:g} deg; the teeth's faces only: {pct(p.faces_over_90)}"
                    + ("" if _agrees(p.faces_over_90, p.phi) else " (not the paper's either)"),
                    _agrees(p.gamma_over_90, p.phi), "fig5")
              for p in std]
    return png, lines, checks


WALL = "contacts.wall.restitution"


def figure5_wall(points: list[Point], fig5: list[Point], out: Path, note: str,
                 ghosts: list[Point] | None = None) -> tuple[Path, list[str], list[Check]]:
    """Fig 5's share moving with the drift against the wall's restitution e_w (fig5_wall), with
    fig5's standard runs at the standard's e_w; the paper's shares marked. ghosts: the
    standard without sphere-sphere contacts (fig5_ghosts), as rows of the table."""
    standard = by_reading(fig5).get(STANDARD, [])
    e_standard = scene_data(STANDARD)["contacts"]["wall"]["restitution"]  # given at 0.1 m/s
    fills = sorted({p.values["particles.fill"] for p in points})
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    rows = []
    for k, fill in enumerate(fills):
        series = sorted([(p.values[WALL], p) for p in points if p.values["particles.fill"] == fill]
                        + [(e_standard, p) for p in standard
                           if p.values["particles.fill"] == fill], key=lambda e: e[0])
        ax.errorbar([e for e, _ in series], [100 * p.gamma_over_90 for _, p in series],
                    [100 * p.gamma_over_90_se for _, p in series], fmt="o-", capsize=2,
                    color=f"C{k}", label=f"phi/phi_c = {series[0][1].phi:.3g}")
        ax.axhline(100 * _paper(series[0][1].phi)[0], color=f"C{k}", ls=":", lw=1.5,
                   label=f"paper at {series[0][1].phi:.3g}: {_paper(series[0][1].phi)[1]}")
        rows += [(f"{p.phi:.3g}", f"{e:g}" + (" (the standard, fig5)" if e == e_standard
                                             else ""),
                  f"{pct(p.gamma_over_90)} ± {pct(p.gamma_over_90_se)}",
                  f"{pct(p.faces_over_90)} ± {pct(p.faces_over_90_se)}", _paper(p.phi)[1])
                 for e, p in series]
        rows += [(f"{p.phi:.3g}", f"{e_standard:g}, no sphere-sphere contacts (fig5_ghosts)",
                  f"{pct(p.gamma_over_90)} ± {pct(p.gamma_over_90_se)}",
                  f"{pct(p.faces_over_90)} ± {pct(p.faces_over_90_se)}", _paper(p.phi)[1])
                 for p in (ghosts or []) if p.values["particles.fill"] == fill]
    ax.set(xlabel="wall restitution e_w at 0.1 m/s",
           ylabel="v_y < 0 after a side-wall contact [%]",
           title="Fig 5's share against the wall's restitution (6.4 Hz, 7.5 mm)")
    png = finish(fig, (ax,), note, out / "fig5_wall.png")
    lines = ["## Fig 5's share against the wall's restitution (standard scene, 6.4 Hz)", "",
             f"{note}.", "",
             *table(("phi/phi_c", "e_w at 0.1 m/s", "v_y < 0 (gamma > 90 deg)",
                     "faces only (tips left out)", "paper"), rows),
             ""]
    return png, lines, []

