# SPDX-License-Identifier: MIT
"""``sawtooth-twin recover``: a recording cut short made whole (complete and indexed)."""
from __future__ import annotations

import argparse
import sys


def add_parser(sub) -> None:
    """Register ``recover``."""
    r = sub.add_parser("recover", help="rewrite a recording cut short (e.g. by SIGKILL or a "
                                       "full disk) or damaged as a complete, indexed MCAP of "
                                       "its complete, intact chunks")
    r.add_argument("mcap", help="MCAP file recorded by the twin node")
    r.add_argument("--out", help="file to write (default: RUN.recovered.mcap beside RUN.mcap)")
    r.add_argument("--overwrite", action="store_true", help="replace an existing --out file")
    r.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """0 when written, 2 when the input cannot be read or the output not written."""
    # the reader (mcap) loads only for the subcommands that read recordings
    from ..recording.reader import RecordingError
    from ..recording.recover import recover

    try:
        r = recover(args.mcap, out=args.out, overwrite=args.overwrite)
    except RecordingError as exc:
        print(f"sawtooth-twin recover: {exc}", file=sys.stderr)
        return 2
    if r.warning:
        print(r.warning, file=sys.stderr)
    print(f"{'recovered' if r.was_cut else 'copied (the file was complete)'} {r.messages} "
          f"messages on {r.topics} topics, up to t = {r.t_end:.6g} s, into {r.out}{r.note}")
    return 0
