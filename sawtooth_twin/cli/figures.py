# SPDX-License-Identifier: MIT
"""``sawtooth-twin figures``: the paper's figures from the sweep CSVs (runs nothing; the
figures are ``studies/paper/``)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import SceneError


def add_parser(sub) -> None:
    """Register ``figures``."""
    fig = sub.add_parser("figures", help="draw the paper's figures from the sweep CSVs "
                                         "(config/sweeps/fig*.yaml) and write summary.md")
    fig.add_argument("--data", default="docs/reproduction",
                     help="folder with <spec>.csv (default: docs/reproduction)")
    fig.add_argument("--out", help="folder for the PNGs and summary.md (default: --data)")
    fig.add_argument("--only", nargs="+", metavar="FIGURE",
                     help="only these figures (fig2, fig4, ...; an unknown name is refused "
                          "with the list of them)")
    fig.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """0, or 2 for an unknown figure name or a foreign CSV."""
    from ..studies.paper import report  # the figures, the engine and matplotlib load only here

    unknown = sorted(set(args.only or ()) - set(report.FIGURES))
    if unknown:
        print(f"sawtooth-twin figures: unknown figure {', '.join(unknown)}; allowed: "
              f"{', '.join(report.FIGURES)}", file=sys.stderr)
        return 2
    try:
        pngs, _ = report.make_figures(args.data, args.out, only=args.only)
    except (ValueError, SceneError) as exc:
        print(f"sawtooth-twin figures: {exc}", file=sys.stderr)
        return 2
    for p in pngs:
        print(f"written {p}")
    print(f"written {Path(args.out or args.data) / 'summary.md'}")
    return 0
