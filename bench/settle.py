# SPDX-License-Identifier: MIT
"""What the one pass per step (``Plan.settle``, ``kernels/step.settle_spheres``) saves: the
bench-lammps workload's kernel with it and without it, side by side in one process, for each
integrator.

Usage (from the repository root):
    .venv/bin/python bench/settle.py [--sizes 126 500 2000 10000] [--methods verlet gear5]
                                     [--repeats 9]

For each size one warmed state (the workload's 0.4 s warm-up) is handed to a simulator with the
one pass and one with the separate passes (the same scene; only the plan's ``settle`` differs,
so the results are bit-identical, which this checks); their runs alternate (``bench/ab.py``),
each of about ``--particle-steps`` particle-steps. Prints the CPU model and one line per size;
writes docs/benchmarks/settle.{md,json}. ``plan.SETTLE_MIN_SPHERES`` is chosen from this.
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench.ab import alternate, command_line, ratio, save_report  # noqa: E402
from bench.cpu import cpu_model  # noqa: E402
from bench.lammps.workload import Workload  # noqa: E402
from sawtooth_twin import Scene, Simulator  # noqa: E402
from sawtooth_twin.engine.plan import SETTLE_MIN_SPHERES, Plan  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[126, 500, 2000, 10000])
    ap.add_argument("--methods", nargs="+", choices=["verlet", "gear5"],
                    default=["verlet", "gear5"])
    ap.add_argument("--repeats", type=int, default=9)
    ap.add_argument("--particle-steps", type=float, default=1e7)
    args = ap.parse_args()
    cpu = cpu_model()
    print(f"CPU: {cpu}", flush=True)
    rows = []
    for method, n in ((m, n) for m in args.methods for n in args.sizes):
        scene = Scene.from_dict(Workload(n).scene_dict(method))
        warm = Simulator(scene)
        warm.run(0.4)
        sims = {}
        for name, settle in (("one pass", True), ("separate", False)):
            sims[name] = Simulator(scene, plan=dataclasses.replace(Plan.of(scene),
                                                                   settle=settle))
            sims[name].set_state(warm.state)
        steps = max(200, round(args.particle_steps / n))
        t = alternate(sims, steps, args.repeats)
        same = np.array_equal(sims["one pass"].state.trans, sims["separate"].state.trans)
        r = {"method": method, "spheres": n, "steps": steps, "one_pass": t["one pass"]["median"],
             "separate": t["separate"]["median"],
             "ratio": ratio(t["one pass"], t["separate"]),
             "cpu_ratio": ratio(t["one pass"], t["separate"], "cpu_runs"),
             "bit_identical": bool(same), "runs": t}
        rows.append(r)
        print(f"  {method:6s} {n:6d} spheres: one pass {r['one_pass']:5.2f}, separate passes "
              f"{r['separate']:5.2f} ns per particle-step, separate / one pass {r['ratio']:.3f} "
              f"(CPU time {r['cpu_ratio']:.3f}); states bit-identical: {same}", flush=True)
    command = command_line()
    lines = [f"`{command}` on {cpu}, {time.strftime('%Y-%m-%d')}: the bench-lammps "
             f"workload, medians of {args.repeats} alternating runs each; separate / one pass: "
             "the median of the repeats' ratios (above 1: the one pass is faster), on wall and "
             f"on CPU time. Plan.of turns the one pass on from {SETTLE_MIN_SPHERES} spheres.", "",
             "| method | spheres | one pass (ns/ps) | separate passes (ns/ps) "
             "| separate / one pass | same, CPU time | states bit-identical |",
             "|---|---|---|---|---|---|---|"]
    lines += [f"| {r['method']} | {r['spheres']} | {r['one_pass']:.2f} | {r['separate']:.2f} | "
              f"{r['ratio']:.3f} | {r['cpu_ratio']:.3f} | {r['bit_identical']} |" for r in rows]
    save_report("settle", lines, cpu=cpu, command=command, rows=rows)


if __name__ == "__main__":
    main()
