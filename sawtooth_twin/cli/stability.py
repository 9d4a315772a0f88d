# SPDX-License-Identifier: MIT
"""``sawtooth-twin stability``: the hard cases, each in a guarded process (the report is
``studies/stability.py``)."""
from __future__ import annotations

import argparse
import time

from ..errors import SceneError


def add_parser(sub) -> None:
    """Register ``stability``."""
    stb = sub.add_parser("stability", help="run the hard cases and write the stability report")
    stb.add_argument("--out", default="docs/stability",
                     help="folder for stability.md and stability.csv (default: docs/stability)")
    stb.add_argument("--timeout", type=float, default=300.0,
                     help="wall seconds before a case counts as a hang and is killed (300)")
    stb.add_argument("--only", nargs="+", metavar="CASE", help="run only these cases")
    stb.add_argument("--quiet", action="store_true", help="no progress bar")
    stb.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """0 unless a case hung or failed (a bug)."""
    from ..studies import stability  # the report and the engine load only for this subcommand

    cases = stability.CASES
    if args.only:
        known = {c.name: c for c in cases}
        bad = [n for n in args.only if n not in known]
        if bad:
            raise SceneError(f"--only: no case {bad[0]!r}; allowed: {', '.join(known)}")
        cases = tuple(known[n] for n in args.only)
    if args.timeout <= 0:
        raise SceneError(f"--timeout = {args.timeout}; allowed: > 0 seconds")
    t0 = time.perf_counter()
    results = stability.run_report(cases, timeout=args.timeout, progress=not args.quiet)
    wall = time.perf_counter() - t0
    argv = "sawtooth-twin stability" + (f" --only {' '.join(args.only)}" if args.only else "") \
        + (f" --timeout {args.timeout:g}" if args.timeout != 300 else "")
    csv_path, md_path = stability.write_report(results, args.out, command=argv, wall_time=wall)
    width = max(len(r.case) for r in results)
    for r in results:
        flag = "" if r.outcome == r.expected else f"  (expected {r.expected})"
        print(f"{r.case:<{width}}  {r.outcome:<8} {r.wall_time:6.1f} s  {r.message[:100]}{flag}")
    print(f"wrote {md_path} and {csv_path} ({wall:.0f} s)")
    return 1 if any(r.outcome in ("hang", "failed") for r in results) else 0
