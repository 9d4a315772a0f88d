# SPDX-License-Identifier: MIT
"""``sawtooth-twin picture``: one frame of a recording drawn as a PNG (spheres, tracers, walls)."""
from __future__ import annotations

import argparse
import sys


def add_parser(sub) -> None:
    """Register ``picture``."""
    p = sub.add_parser("picture", help="draw one frame of a recorded MCAP as a PNG: the "
                                       "spheres to scale, tracers coloured, the walls")
    p.add_argument("mcap", help="MCAP file recorded by the twin node")
    p.add_argument("--png", required=True, help="the picture to write")
    p.add_argument("--at", type=float, metavar="SECONDS",
                   help="the frame at or before this simulated time [s] (default: the last)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """0, or 2 for a recording that cannot be drawn."""
    # the reader (mcap) and matplotlib load only for this subcommand
    from ..recording.picture import draw_frame
    from ..recording.reader import RecordingError

    try:
        pic = draw_frame(args.mcap, args.png, at=args.at)
    except RecordingError as exc:
        print(f"sawtooth-twin picture: {exc}", file=sys.stderr)
        return 2
    print(f"written {pic.png}: t = {pic.time:.6g} s, {pic.spheres} spheres, "
          f"{pic.tracers} tracers{pic.note}")
    return 0
