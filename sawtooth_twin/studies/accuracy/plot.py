# SPDX-License-Identifier: MIT
"""work_precision.png: one log-log panel per study present, error against wall time, one line
per integrator, dt written at the points."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Sequence

import numpy as np

from ...engine.integrators import METHODS
from ..plotting import pyplot, save
from .analysis import Row
from .cases import RESOLVED_SIGMAS, STUDIES, TOLERANCE, fmt_dt

_COLOURS = {"gear5": "tab:blue", "verlet": "tab:orange"}


def write_plot(rows: Sequence[Row], path: str | Path) -> Path:
    """work_precision.png: one log-log panel per study present (error against wall time, one
    line per integrator, dt written at the points)."""
    plt = pyplot()
    present = [s for s in STUDIES if any(r.study == s for r in rows)]
    fig, axes = plt.subplots(1, max(1, len(present)), figsize=(6.2 * max(1, len(present)), 5.4),
                             squeeze=False)
    for ax, s in zip(axes[0], present):
        {"a": _panel_a, "b": _panel_b, "c": _panel_c}[s](ax, [r for r in rows if r.study == s])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_minor_formatter(plt.NullFormatter())
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=7, loc="best")
    return save(fig, Path(path))


def _annotate(ax, xs, ys, dts, colour) -> None:
    for x, y, dt in zip(xs, ys, dts):
        if math.isfinite(x) and math.isfinite(y) and y > 0:
            ax.annotate(f"{dt:.2g}", (x, y), textcoords="offset points", xytext=(3, 3),
                        fontsize=6, color=colour)


def _series(rows: Sequence[Row], method: str, quantity: str) -> list[Row]:
    """The finished rows of one integrator and quantity, in dt order."""
    return sorted((r for r in rows if r.method == method and r.quantity == quantity and
                   r.status == "ok"), key=lambda r: r.dt)


def _error_lines(ax, rows: Sequence[Row], lines: Sequence[tuple[str, str, str]]) -> None:
    """Error against wall time of each integrator, one line per (quantity, style, label with
    {m} for the method); the first quantity gets its dt written at the points."""
    for m in METHODS:
        for k, (q, style, label) in enumerate(lines):
            sel = _series(rows, m, q)
            if not sel:
                continue
            xs, ys = [r.wall_time for r in sel], [r.error for r in sel]
            ax.plot(xs, ys, style, color=_COLOURS.get(m), ms=4, lw=1, label=label.format(m=m))
            if k == 0:
                _annotate(ax, xs, ys, [r.dt for r in sel], _COLOURS.get(m))


def _panel_a(ax, rows: Sequence[Row]) -> None:
    _error_lines(ax, rows, (("restitution", "o-", "{m}: restitution"),
                            ("duration", "s--", "{m}: contact duration")))
    ax.set_xlabel("wall time of the collisions [s]")
    ax.set_ylabel("largest relative error")
    ax.set_title("(a) single collisions vs scipy reference (dt [s] at the points)", fontsize=9)


def _panel_b(ax, rows: Sequence[Row]) -> None:
    _error_lines(ax, rows, (("position", "o-", "{m} vs gear5 reference"),
                            ("position_own", "^:", "{m} vs {m} at the reference dt")))
    floor = [r for r in rows if r.quantity == "reference_check"]
    if floor:
        ax.axhline(floor[0].error, color="grey", ls="--", lw=1,
                   label=f"reference uncertainty (gear5 {floor[0].dt:.2g} vs reference)")
    ax.set_xlabel("wall time of the run [s]")
    ax.set_ylabel("largest position difference [m]")
    ax.set_title("(b) trajectory of a short dense run vs gear5 reference", fontsize=9)


def _panel_c(ax, rows: Sequence[Row]) -> None:
    drift = [r for r in rows if r.quantity == "drift_speed" and math.isfinite(r.error)
             and r.error != 0.0]
    for m in METHODS:
        sel = sorted((r for r in drift if r.method == m), key=lambda r: r.dt)
        if not sel:
            continue
        colour = _COLOURS.get(m)
        xs = np.array([r.wall_time for r in sel])
        ys = np.array([abs(r.error) for r in sel])
        es = np.array([r.error_stderr for r in sel])
        ax.plot(xs, ys, "-", color=colour, lw=1, label=f"{m}: |drift - reference| / reference")
        for r, x, y, e in zip(sel, xs, ys, es):
            filled = bool(r.resolved)
            marker = "o" if r.checked else "D"
            ax.errorbar([x], [y], yerr=[[min(e, 0.9 * y)], [e]], fmt=marker, color=colour,
                        ms=5, mfc=colour if filled else "white", capsize=2, lw=1)
            note = fmt_dt(r.dt) + ("" if r.checked else " unchecked") + \
                ("" if r.status == "ok" else " (failed seeds)")
            ax.annotate(note, (x, y), textcoords="offset points", xytext=(4, 2), fontsize=6,
                        color=colour)
    sig = [RESOLVED_SIGMAS * r.error_stderr for r in drift if math.isfinite(r.error_stderr)]
    if sig:
        band = float(np.median(sig))
        ax.axhspan(1e-4, band, color="grey", alpha=0.15,
                   label=f"noise: {RESOLVED_SIGMAS:g} sigma of a difference ({100 * band:.1f} %,"
                         " median)")
    ax.axhline(TOLERANCE, color="red", ls="--", lw=1, label=f"{100 * TOLERANCE:g} % criterion")
    ax.plot([], [], "o", mfc="white", color="k", label="open: not resolved (< 2 sigma)")
    ax.plot([], [], "D", color="k", label="diamond: past the check (unchecked)")
    small = [abs(r.error) for r in drift if abs(r.error) > 0]
    ax.set_ylim(bottom=min([1e-3] + [0.5 * x for x in small]))
    ax.set_xlabel("wall seconds per simulated second (median of seeds)")
    ax.set_ylabel("relative drift difference (error bars: 1 sigma)")
    ax.set_title("(c) drift speed, standard scene, vs gear5 at the smallest dt", fontsize=9)


