# SPDX-License-Identifier: MIT
"""The pieces every figure of the study draws with: number formatting, error-bar series (open
markers for points whose runs hit their cap, with their legend entry), the paper's regime
borders, the note on the runs under each plot, and a :class:`Check`, one row of summary.md's
opening table. The figures themselves: ``fill.py`` (Figs 2 and 8, the kinetic energy),
``walls.py`` (Figs 4 and 5), ``amplitude.py`` (Fig 6), ``shift.py`` (Fig 7)."""
from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

from ..plotting import save
from .fits import DILUTE_END, JAMMING_START, line_fit
from .readings import OPEN_LABEL
from .runs import Point


@dataclass(frozen=True)
class Check:
    """One claim of the paper against the standard scene: the figure, what the paper states,
    what the twin gives, whether that is within the paper's stated error (``within``; the
    criterion is part of ``paper``), and ``cause``: the key of ``verdict.CAUSES`` that names
    why not (or what limits the comparison)."""
    figure: str
    paper: str
    twin: str
    within: bool
    cause: str = ""


def mm(v: float) -> str:
    """A speed [m/s] as mm/s with 3 significant digits ("n/a" when not finite)."""
    return f"{v * 1e3:.3g}" if math.isfinite(v) else "n/a"


def pct(x: float) -> str:
    """A fraction as a percentage with one decimal ("n/a" when not finite)."""
    return f"{100 * x:.1f} %" if math.isfinite(x) else "n/a"


def pm(x: float, se: float, digits: int = 2) -> str:
    """'x ± se' with ``digits`` decimals ("n/a" when x is not finite)."""
    return f"{x:.{digits}f} ± {se:.{digits}f}" if math.isfinite(x) else "n/a"


def errorbar(ax, points: Sequence[Point], x: Callable[[Point], float], y: Callable[[Point], float],
             se: Callable[[Point], float], *, label: str, scale: float = 1e3, **kw) -> Any:
    """One series (matplotlib's ErrorbarContainer returned); points whose runs did not all
    finish their laps get open markers, the first of them on ``ax`` the OPEN_LABEL entry."""
    line = ax.errorbar([x(p) for p in points], [scale * y(p) for p in points],
                       yerr=[scale * se(p) for p in points], capsize=2, label=label, **kw)
    colour = line[0].get_color()
    open_ = [p for p in points if p.complete < p.seeds]
    if open_:
        ax.plot([x(p) for p in open_], [scale * y(p) for p in open_], kw.get("marker", "o"),
                mfc="white", color=colour, ms=kw.get("ms", 4) + 1, zorder=5, ls="")
        if OPEN_LABEL not in ax.get_legend_handles_labels()[1]:  # one entry per axes
            ax.plot([], [], "o", mfc="white", color="grey", ls="", label=OPEN_LABEL)
    return line


def mark_regimes(ax, *, label: bool = True) -> None:
    """The paper's regime borders (DILUTE_END, JAMMING_START) as dashed lines on ``ax``."""
    for k, b in enumerate((DILUTE_END, JAMMING_START)):
        ax.axvline(b, ls="--", color="grey", lw=0.8,
                   label=f"paper: regime borders {DILUTE_END:g}, {JAMMING_START:g}"
                   if label and k == 0 else "_nolegend_")


def finish(fig, axes: Sequence[Any], note: str, png: Path) -> Path:
    """Grid and legend on every axes, the runs' note under the figure, saved to ``png``."""
    for ax in axes:
        ax.grid(True, which="both", alpha=0.25)
        if ax.get_legend_handles_labels()[1]:
            ax.legend(fontsize=7)
    width = fig.get_size_inches()[0]
    fig.text(0.005, 0.005, textwrap.fill(note, int(16 * width)), fontsize=7, va="bottom")
    fig.tight_layout(rect=(0, 0.045 + 0.02 * (len(note) > 16 * width), 1, 1))
    return save(fig, png, tight=False)


def local_exponent(points: Sequence[Point], lo: float, hi: float) -> tuple[float, float]:
    """:func:`line_fit`'s exponent over lo <= phi <= hi and its standard error."""
    return line_fit(points, lo, hi)


def neighbour_exponents(points: Sequence[Point]) -> list[tuple[float, float, float]]:
    """The local exponent along a fill series: between each two neighbouring fills with a
    positive drift, d log v / d log phi at their geometric mean fill, with its standard error
    from the two points' errors: [(phi, exponent, se)]."""
    pos = sorted((p for p in points if p.drift > 0), key=lambda p: p.phi)
    out = []
    for a, b in zip(pos, pos[1:]):
        span = math.log(b.phi / a.phi)
        out.append((math.sqrt(a.phi * b.phi), math.log(b.drift / a.drift) / span,
                    math.hypot(a.drift_se / a.drift, b.drift_se / b.drift) / span))
    return out
