# SPDX-License-Identifier: MIT
"""``sawtooth-twin sweep``: a grid of scenes on Dask into one resumable CSV (the sweep is
``studies/``: spec, protocol, store, runner)."""
from __future__ import annotations

import argparse
from pathlib import Path

from ..engine.integrators import METHODS


def add_parser(sub) -> None:
    """Register ``sweep``."""
    swp = sub.add_parser("sweep", help="run a grid of scenes on Dask into one CSV (resumes)")
    swp.add_argument("spec", help="sweep spec (YAML), or the name of one in config/sweeps")
    swp.add_argument("--out", help="CSV to write, or to resume (default: <spec name>.csv here)")
    where = swp.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                       help="run on this existing Dask scheduler's workers")
    where.add_argument("--workers", type=int,
                       help="local worker processes (default: one per core)")
    swp.add_argument("--method", choices=METHODS,
                     help="override every run's integrator")
    swp.add_argument("--dt", type=float, help="override every run's time step [s]")
    swp.add_argument("--fast", action="store_true",
                     help="use the cheapest integrator and dt that keep the standard scene's "
                          "drift and its single collisions' restitution within 2 %% of the "
                          "reference (docs/accuracy; not with --method/--dt)")
    swp.add_argument("--quiet", action="store_true", help="no progress bar")
    swp.set_defaults(func=lambda args: run(args, swp))


def run(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    """0 when every run has its row, 1 when tasks were lost, 130 when interrupted (rerun the
    same command to resume)."""
    if args.fast and (args.method is not None or args.dt is not None):
        parser.error("--fast sets both the integrator and dt; give either --fast or "
                     "--method/--dt")
    # the sweep, the engine and Dask load only for this subcommand
    from ..studies.accuracy.analysis import FAST_INTEGRATOR
    from ..studies.spec import find_spec, load_spec
    from ..studies.sweep import run_sweep

    spec = load_spec(find_spec(args.spec))
    out = Path(args.out or f"{spec.name}.csv")
    integrator = dict(FAST_INTEGRATOR) if args.fast else {"method": args.method, "dt": args.dt}
    try:
        summary = run_sweep(spec, out, scheduler=args.scheduler, workers=args.workers,
                            integrator=integrator, progress=not args.quiet)
    except KeyboardInterrupt:
        print(f"sweep {spec.name}: interrupted; finished runs are in {out}, rerun the same "
              "command to resume")
        return 130
    counts = ", ".join(f"{n} {s}" for s, n in sorted(summary.statuses.items())) or "nothing new"
    print(f"sweep {spec.name}: {summary.total} runs, {summary.skipped} already in {out}, "
          f"{summary.executed} run now ({counts}) in {summary.wall_time:.3g} s")
    for message in summary.lost:
        print(f"lost (rerun to redo): {message}")
    return 1 if summary.lost else 0
