# SPDX-License-Identifier: MIT
"""``sawtooth-twin verify``: a recording re-run through the engine, compared pose by pose."""
from __future__ import annotations

import argparse
import sys


def add_parser(sub) -> None:
    """Register ``verify``."""
    v = sub.add_parser("verify", help="replay a recording through the engine and compare the "
                                      "poses (exit 0 when identical)")
    v.add_argument("mcap", help="MCAP file recorded by the twin node (one cut short is "
                                "compared as far as its complete chunks go, a damaged part "
                                "is skipped; each with a warning)")
    v.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """0 when every frame compared is reproduced exactly, 1 when not (the engine differs: every
    message compared passed its checks), 2 for a file that cannot be compared."""
    # the engine (numba) and the reader (mcap) load only for this subcommand
    from ..recording.reader import RecordingError
    from ..recording.verify import reproduce

    try:
        c = reproduce(args.mcap)
    except RecordingError as exc:
        print(f"sawtooth-twin verify: {exc}", file=sys.stderr)
        return 2
    print(f"{c.frames} frames, {c.commands} commands ({c.rejected} refused again): largest "
          f"position difference {c.max_difference:.3g} m"
          + (" (recovered: the file has no summary)" if c.recovered else "")
          + (f"; compared up to t = {c.stopped_at:.6g} s, where a damaged part may hold a "
             "command" if c.stopped_at is not None else "") + c.note)
    return 0 if c.frames and c.max_difference == 0.0 else 1
