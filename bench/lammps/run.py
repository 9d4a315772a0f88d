# SPDX-License-Identifier: MIT
"""Cross-check and benchmark the engine against LAMMPS on the shared straight-channel workload.

Usage (from the repository root; needs ``lmp``, e.g. ``apt-get install lammps``):

    .venv/bin/python -m bench.lammps.run [--sizes 126 500 2000 10000] [--repeats 3]
        [--duration 0.6] [--warmup 0.4] [--core 1] [--profile] [--out docs/benchmarks]

For every size and repeat (repeat r starts both codes from seed r), LAMMPS and the engine's
gear5 and verlet run one after another, in an order that rotates with the repeat, all pinned to
one core. Each runs ``warmup`` seconds (untimed), then ``duration`` seconds timed and sampled at
the same steps (see ``analysis``). Writes lammps.csv, lammps.md and lammps.png to ``--out``.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from tqdm import tqdm

from ..cpu import cpu_model
from .analysis import OBSERVABLES, agreement, block_estimates
from .engine_side import run_engine
from .lammps_side import lammps_binary, run_lammps
from .profile import kernel_breakdown
from .report import write_report
from .workload import Workload

ROOT = Path(__file__).resolve().parents[2]
METHODS = ("gear5", "verlet")
CODES = ("lammps",) + METHODS


def _steps(seconds: float, dt: float, multiple: int) -> int:
    """A whole number of sampling intervals covering ``seconds`` (at least two)."""
    return max(2, round(seconds / (dt * multiple))) * multiple


def pin_to_core(core: int | None) -> int:
    """Pin this process (and the lmp it starts) to one core: ``core``, or the last one allowed."""
    allowed = sorted(os.sched_getaffinity(0))
    if core is None:
        core = allowed[-1]
    if core not in allowed:
        raise SystemExit(f"--core {core}: not one of the allowed cores {allowed}")
    os.sched_setaffinity(0, {core})
    return core


def run_size(n: int, args: argparse.Namespace, core: int, workdir: Path, bar: tqdm) -> dict:
    """Every repeat of every code at one size; returns the per-run records and estimates."""
    base = Workload(n)
    dt = base.dt
    sample = args.sample_every
    warm = _steps(args.warmup, dt, sample)
    steps = _steps(args.duration, dt, sample)
    kw = dict(warmup_steps=warm, steps=steps, sample_every=sample, burst=args.burst)
    runs = []
    for r in range(args.repeats):
        w = Workload(n, seed=r)
        order = CODES[r % len(CODES):] + CODES[:r % len(CODES)]
        for code in order:
            bar.set_description(f"{n} spheres, repeat {r + 1}/{args.repeats}: {code}")
            if code == "lammps":
                res = run_lammps(w, workdir / f"n{n}_r{r}", core=core, **kw)
                rec = {"code": code, "seconds": res.seconds, "cpu_seconds": res.cpu_seconds,
                       "loop_time": res.loop_time, "sections": res.sections,
                       "builds": res.neighbour_builds, "rows": res.rows,
                       "version": res.version}
            else:
                res = run_engine(w, code, **kw)
                rec = {"code": code, "seconds": res.timing.seconds,
                       "cpu_seconds": res.timing.cpu_seconds, "builds": res.neighbour_builds,
                       "rows": res.rows, "exact_starts": res.exact_contact_starts,
                       "subnormals": res.subnormals}
            rec["repeat"] = r
            for row in rec["rows"]:
                row["run"] = r
            runs.append(rec)
            bar.update(1)
    physics = {}
    for code in CODES:
        rows = [row for rec in runs if rec["code"] == code for row in rec["rows"]]
        physics[code] = block_estimates(rows, base, sample, warm)
    z = {m: {o: agreement(physics["lammps"][o], physics[m][o]) for o in OBSERVABLES}
         for m in METHODS}
    speed, ratios, cpu_ratios = {}, {}, {}
    for code in CODES:
        mine = [rec for rec in runs if rec["code"] == code]
        med = statistics.median(rec["seconds"] for rec in mine)
        cpu = statistics.median(rec["cpu_seconds"] for rec in mine)
        speed[code] = {"seconds": med, "all_seconds": [rec["seconds"] for rec in mine],
                       "cpu_seconds": cpu, "particle_steps_per_s": n * steps / med,
                       "cpu_particle_steps_per_s": n * steps / cpu}
    for m in METHODS:
        for key, out in (("seconds", ratios), ("cpu_seconds", cpu_ratios)):
            out[m] = statistics.median(a[key] / b[key] for a in runs if a["code"] == "lammps"
                                       for b in runs if b["code"] == m
                                       and b["repeat"] == a["repeat"])
    lmp_runs = [rec for rec in runs if rec["code"] == "lammps"]
    sections = {k: statistics.median([rec["sections"].get(k, 0.0) for rec in lmp_runs])
                for k in lmp_runs[0]["sections"]}
    exact = {m: sum(rec["exact_starts"] for rec in runs if rec["code"] == m)
             / (args.repeats * n * steps * dt) for m in METHODS}
    return {"spheres": n, "length": base.length, "warmup_steps": warm, "steps": steps,
            "runs": runs, "physics": physics, "z": z, "speed": speed, "ratio": ratios,
            "cpu_ratio": cpu_ratios,
            "lammps_sections": sections, "lammps_loop_time": statistics.median(
                [rec["loop_time"] for rec in lmp_runs]),
            "exact_collision_rate": exact, "version": lmp_runs[0]["version"],
            "subnormals": {m: max(rec["subnormals"] for rec in runs if rec["code"] == m)
                           for m in METHODS}}


def main(argv: list[str] | None = None) -> list[dict]:
    """Run the benchmark (arguments as on the command line); returns the per-size results."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[126, 500, 2000, 10000])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--duration", type=float, default=0.6,
                    help="timed and sampled simulated seconds per run")
    ap.add_argument("--warmup", type=float, default=0.4, help="untimed simulated seconds first")
    ap.add_argument("--sample-every", type=int, default=1000, help="steps between snapshot pairs")
    ap.add_argument("--burst", type=int, default=50, help="steps between A and B of a pair")
    ap.add_argument("--core", type=int, default=None, help="core to pin to (default: the last)")
    ap.add_argument("--profile", action="store_true",
                    help="also time each engine kernel alone at each size (profile.py)")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "benchmarks")
    args = ap.parse_args(argv)
    if lammps_binary() is None:
        raise SystemExit("LAMMPS is not installed: no 'lmp' on PATH (apt-get install lammps)")
    bad = [n for n in args.sizes if n < 2]
    if bad or args.repeats < 2:
        raise SystemExit(f"--sizes must be >= 2 (got {bad}) and --repeats >= 2 (got "
                         f"{args.repeats}): the errors come from blocks of several runs")
    period = round(1.0 / (Workload(2).frequency * Workload(2).dt))
    if (args.sample_every < 2 or period % args.sample_every
            or not 0 < args.burst < args.sample_every):
        raise SystemExit(f"--sample-every = {args.sample_every} must divide the drive period of "
                         f"{period} steps, and 0 < --burst = {args.burst} < --sample-every")
    if not (args.duration > 0 and args.warmup >= 0):
        raise SystemExit(f"--duration = {args.duration} must be > 0 and --warmup = "
                         f"{args.warmup} >= 0 [s]")
    machine = cpu_model()
    print(f"CPU: {machine}", flush=True)
    allowed = os.sched_getaffinity(0)
    core = pin_to_core(args.core)
    try:
        results, wall = _run_all(args, core)
    finally:
        os.sched_setaffinity(0, allowed)  # a caller (e.g. a test session) gets its cores back
    meta = {"command": "python -m bench.lammps.run " + " ".join(sys.argv[1:] if argv is None
                                                                else argv),
            "wall_time_s": wall, "core": core,
            "machine": machine,
            "lammps": results[0]["version"], "date": time.strftime("%Y-%m-%d"),
            "duration": args.duration, "warmup": args.warmup, "repeats": args.repeats,
            "sample_every": args.sample_every, "burst": args.burst,
            "workload": Workload(args.sizes[0]).describe(),
            "lammps_constants": Workload(args.sizes[0]).lammps_constants()}
    paths = write_report(results, meta, args.out)
    print(f"wall time {meta['wall_time_s']:.0f} s; wrote " + ", ".join(str(p) for p in paths))
    return results


def _run_all(args: argparse.Namespace, core: int) -> tuple[list[dict], float]:
    """Every size (and its profile); returns the results and the wall time [s]."""
    t_start = time.perf_counter()
    results = []
    with tempfile.TemporaryDirectory(prefix="lammps-bench-") as tmp, \
            tqdm(total=len(args.sizes) * args.repeats * len(CODES), unit="run") as bar:
        for n in args.sizes:
            res = run_size(n, args, core, Path(tmp), bar)
            if args.profile:
                bar.set_description(f"{n} spheres: engine profile")
                w = Workload(n)
                res["profile"] = {m: kernel_breakdown(
                    w, m, warmup_steps=_steps(args.warmup, w.dt, 1000),
                    calls=max(100, round(1e6 / n))) for m in METHODS}
            results.append(res)
    return results, time.perf_counter() - t_start


if __name__ == "__main__":
    main()
