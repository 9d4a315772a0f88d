# SPDX-License-Identifier: MIT
"""``sawtooth-twin accuracy``: each integrator's error against its run time (the study is
``studies/accuracy/``)."""
from __future__ import annotations

import argparse
import math
import time

from ..errors import SceneError

STUDIES = ("a", "b", "c")  # as studies.accuracy.cases.STUDIES (this module loads no study)


def add_parser(sub) -> None:
    """Register ``accuracy``."""
    acc = sub.add_parser("accuracy", help="measure each integrator's error against its run "
                                          "time and write the accuracy report")
    acc.add_argument("--out", default="docs/accuracy",
                     help="folder for accuracy.md, accuracy.csv and work_precision.png "
                          "(default: docs/accuracy)")
    acc.add_argument("--only", nargs="+", choices=STUDIES,
                     help="run only these studies: a (single collisions), b (trajectory), "
                          "c (drift speed)")
    acc.add_argument("--workers", type=int,
                     help="local Dask worker processes (default: one per core; 0: run in "
                          "this process)")
    acc.add_argument("--seeds", type=int, default=10, help="seeds per dt in study c (10)")
    acc.add_argument("--duration", type=float, default=17.0,
                     help="simulated seconds per run in study c, warm-up included (17)")
    acc.add_argument("--warmup", type=float, default=2.0,
                     help="seconds left out of study c's drift (2)")
    acc.add_argument("--quiet", action="store_true", help="no progress bar")
    acc.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the studies, write the report, print the conclusion."""
    # the study, the engine, Dask and matplotlib load only for this subcommand
    from ..studies.accuracy import analysis, cases, report
    from ..studies.accuracy.run import run_studies

    only = tuple(args.only or STUDIES)
    if args.seeds < 2:
        raise SceneError(f"--seeds = {args.seeds}; allowed: an integer >= 2 (the error comes "
                         "from the scatter between seeds)")
    if not (0 <= args.warmup < args.duration):
        raise SceneError(f"--warmup = {args.warmup:g}, --duration = {args.duration:g}; "
                         "allowed: 0 <= warmup < duration [s]")
    if args.workers is not None and args.workers < 0:
        raise SceneError(f"--workers = {args.workers}; allowed: 0 (this process) or more")
    drift = cases.DriftSetup(seeds=args.seeds, duration=args.duration, warmup=args.warmup)
    engine = report.engine_version()  # now: the workers import this code, whatever changes later
    t0 = time.perf_counter()
    studies = []
    if "a" in only:
        studies.append(analysis.collision_study())
    if "b" in only:
        studies.append(analysis.trajectory_study())
    if "c" in only:
        studies.append(analysis.drift_study(setup=drift))
    rows = run_studies(studies, workers=args.workers, progress=not args.quiet)
    wall = time.perf_counter() - t0
    default = cases.DRIFT
    argv = "sawtooth-twin accuracy" + (f" --only {' '.join(only)}" if args.only else "") + \
        "".join(f" --{k} {v:g}" for k, v, d in (("seeds", drift.seeds, default.seeds),
                                               ("duration", drift.duration, default.duration),
                                               ("warmup", drift.warmup, default.warmup))
                if v != d)
    paths = report.write_report(rows, args.out, command=argv, wall_time=wall, drift=drift,
                                engine=engine)
    c = analysis.conclude(rows)
    if c is not None:
        error = f"{100 * c.error:+.1f} %" if math.isfinite(c.error) else ""
        print(f"cheapest within {100 * c.tolerance:g} % of the reference drift: {c.method} at "
              f"dt = {c.dt:.3g} s ({error} +- {100 * c.error_stderr:.1f} %; "
              f"{cases.RESOLVED_SIGMAS:g} sigma = {100 * c.resolution:.1f} %), "
              f"{c.speedup:.1f}x faster than {c.baseline[0]} at {c.baseline[1]:g} s")
        fast = analysis.FAST_INTEGRATOR
        if (c.method, c.dt) != (fast["method"], fast["dt"]):
            print(f"note: sweep --fast uses {fast}; this run concludes otherwise")
    print(f"wrote {', '.join(str(p) for p in paths)} ({wall:.0f} s)")
    return 0
