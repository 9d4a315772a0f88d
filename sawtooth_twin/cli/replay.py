# SPDX-License-Identifier: MIT
"""``sawtooth-twin replay``: a recorded MCAP -> rerun (an .rrd file and/or a viewer)."""
from __future__ import annotations

import argparse
import sys

from ..dependencies import require


def add_parser(sub) -> None:
    """Register ``replay``."""
    rep = sub.add_parser("replay", help="log a recorded MCAP to rerun (.rrd file or viewer)")
    rep.add_argument("mcap", help="MCAP file recorded by the twin node; a file cut short "
                                  "(e.g. the recorder was killed) replays its complete "
                                  "chunks, a damaged part is skipped; each with a warning")
    rep.add_argument("--rrd", help="write the rerun recording to this file "
                                   "(default without --spawn: the MCAP's name with .rrd)")
    rep.add_argument("--spawn", action="store_true", help="open a rerun viewer and stream to it")
    rep.add_argument("--velocities", action="store_true", help="add velocity arrows")
    rep.add_argument("--namespace", help="which twin, when the file holds several")
    rep.add_argument("--radius", type=float,
                     help="sphere radius [m] (default: from the recording's metadata)")
    rep.add_argument("--quiet", action="store_true", help="no progress bar")
    rep.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Replay, print what was logged; exit status 2 for input that cannot be replayed."""
    require("rerun")  # optional: one line when it is not installed
    from ..recording.replay import ReplayError, replay  # rerun loads only for this subcommand

    try:
        s = replay(args.mcap, rrd=args.rrd, spawn=args.spawn, velocities=args.velocities,
                   namespace=args.namespace, radius=args.radius, progress=not args.quiet)
    except ReplayError as exc:
        print(f"sawtooth-twin replay: {exc}", file=sys.stderr)
        return 2
    print(f"replayed {s.frames} frames, {s.t_start:.6g} s to {s.t_end:.6g} s simulated"
          f"{f' (namespace {s.namespace})' if s.namespace else ''}"
          f"{' (recovered: the file has no summary)' if s.recovered else ''}{s.note}")
    print(f"entities  {', '.join(s.entities)}")
    if s.rrd is not None:
        print(f"written   {s.rrd}")
    return 0
