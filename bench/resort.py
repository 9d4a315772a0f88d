# SPDX-License-Identifier: MIT
"""What the spatial re-sort (engine/ordering.py) saves: ns per particle-step with it on and off.

Usage (from the repository root):
    .venv/bin/python bench/resort.py [--sizes 2000 10000] [--repeats 7] [--methods verlet gear5]

Cases: the standard scene (126 spheres, bench/engine_speed.py's, after 0.5 s), the same
sawtooth channel with ``--channel-cells`` cells (10,004 spheres, engine_speed's scaling
rows, after 0.2 s) and the bench-lammps workload (bench/lammps/workload.py, the engine alone,
after its 0.4 s warm-up) at each size, each in two numberings: as built (the engine and the workload number spheres along
the channel, so the order starts sorted) and shuffled (the same state with the spheres
renumbered at random, as a scene listing its positions in any order would be). For each case
one warmed state is handed (``set_state``) to a simulator with the re-sort and one without;
their runs alternate, each of about ``--particle-steps`` particle-steps, and each figure is the
median of the repeats, the ratio the median of the repeats' off / on ratios (the machine is
shared and noisy). Prints the CPU model; writes docs/benchmarks/resort.{md,json}.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench.ab import alternate, command_line, ratio, save_report  # noqa: E402
from bench.cpu import cpu_model  # noqa: E402
from bench.engine_speed import standard  # noqa: E402
from bench.lammps.workload import Workload  # noqa: E402
from sawtooth_twin import Scene, Simulator  # noqa: E402
from sawtooth_twin.engine.kernels.cell_list import build_neighbours  # noqa: E402
from sawtooth_twin.engine.kernels.reorder import resort_spheres  # noqa: E402
from sawtooth_twin.engine.state import State  # noqa: E402


def renumbered(state: State, new_to_old: np.ndarray) -> State:
    """``state`` with sphere k the old sphere new_to_old[k]."""
    return State(**{name: (a.copy() if name == "step" else np.take(
        a, new_to_old, axis=1 if name in ("trans", "rot") else 0))
        for name, a in vars(state).items()})


def case(scene: Scene, warmup: float, shuffle: bool) -> dict[str, Simulator]:
    """Simulators with the re-sort on and off, both at one warmed state."""
    warm = Simulator(scene, resort=False)
    warm.run(warmup)
    state = warm.state
    if shuffle:
        state = renumbered(state, np.random.default_rng(0).permutation(len(warm.tracers)))
    sims = {}
    for name, resort in (("on", True), ("off", False)):
        sims[name] = Simulator(scene, resort=resort)
        sims[name].set_state(state)
    return sims


def measure(sims: dict[str, Simulator], steps: int, repeats: int) -> dict:
    """The two simulators timed side by side (``bench/ab.py``), with the lists' slot gaps and
    the cost of one re-sort."""
    n = len(sims["on"].tracers)
    t = alternate(sims, steps, repeats)
    on = sims["on"]
    pairs = on.neighbours.pairs()
    return {"spheres": n, "steps": steps, "on": t["on"]["median"], "off": t["off"]["median"],
            "ratio": ratio(t["on"], t["off"]), "cpu_ratio": ratio(t["on"], t["off"], "cpu_runs"),
            "runs_on": t["on"]["runs"], "runs_off": t["off"]["runs"],
            "cpu_on": t["on"]["cpu_runs"], "cpu_off": t["off"]["cpu_runs"],
            "sorts": int(on.order.sorts[0]),
            "builds": int(on.neighbours.builds[0]),
            "slot_gap_on": float(np.median(np.abs(pairs[:, 0] - pairs[:, 1]))),
            "slot_gap_off": float(np.median(np.abs(np.diff(sims["off"].neighbours.pairs(),
                                                             axis=1)))),
            **resort_cost(on)}


def resort_cost(sim: Simulator, calls: int = 20) -> dict:
    """ns per sphere of one re-sort (kernels/reorder.py) and of one pair-list build, each on
    copies of ``sim``'s arrays (best of ``calls``)."""
    s, nl = sim.kernel_state.copy(), sim.neighbours.copy()
    prm = sim.kernel_params
    n = s.trans.shape[1]
    events = (np.zeros((1, 4)), np.zeros(1, np.int64), np.zeros((1, 7)), np.zeros(1, np.int64))
    pairs = (nl.pair_start, nl.pair_i, nl.pair_j, nl.pair_since, nl.spare_start, nl.spare_j,
             nl.spare_since)
    ids = sim.order.ids.copy()
    spheres = (s.trans, s.rot, s.anchor, s.image, s.rolling, s.slip_u, s.wall_since,
               s.wall_last)
    best = {"resort_ns_per_sphere": np.inf, "build_ns_per_sphere": np.inf}
    for _ in range(calls):
        t0 = time.perf_counter()
        resort_spheres(spheres, ids, prm.cutoff, prm.period, pairs, events)
        t1 = time.perf_counter()
        build_neighbours(s.trans[0], prm.cutoff, prm.period, *pairs[:3], True, *pairs[3:])
        t2 = time.perf_counter()
        best["resort_ns_per_sphere"] = min(best["resort_ns_per_sphere"], (t1 - t0) / n * 1e9)
        best["build_ns_per_sphere"] = min(best["build_ns_per_sphere"], (t2 - t1) / n * 1e9)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[2000, 10000])
    ap.add_argument("--methods", nargs="+", default=["verlet", "gear5"])
    ap.add_argument("--channel-cells", type=int, nargs="*", default=[794],
                    help="sawtooth channels of this many cells at fill 0.6 (794: 10,004 spheres)")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--particle-steps", type=float, default=1e7)
    args = ap.parse_args()
    cpu = cpu_model()
    print(f"CPU: {cpu}", flush=True)
    rows = []
    for method in args.methods:
        cases = [("standard scene", standard(method), 0.5)]
        cases += [("sawtooth channel", standard(method, cells=c), 0.2)
                  for c in args.channel_cells]
        cases += [("workload", Scene.from_dict(Workload(n).scene_dict(method)), 0.4)
                  for n in args.sizes]
        for label, scene, warmup in cases:
            for shuffle in (False, True):
                sims = case(scene, warmup, shuffle)
                n = len(sims["on"].tracers)
                r = measure(sims, max(200, round(args.particle_steps / n)), args.repeats)
                r.update(case=label, method=method,
                         numbering="shuffled" if shuffle else "as built")
                rows.append(r)
                print(f"  {method:6s} {label:16s} {n:6d} spheres, {r['numbering']:8s}: "
                      f"re-sort on {r['on']:5.1f}, off {r['off']:5.1f} ns per particle-step, "
                      f"off/on {r['ratio']:.3f} (CPU time {r['cpu_ratio']:.3f}; median slot gap "
                      f"of a pair on {r['slot_gap_on']:g}, off {r['slot_gap_off']:g}; "
                      f"{r['sorts']} re-sorts in {r['builds']} builds; one re-sort "
                      f"{r['resort_ns_per_sphere']:.0f}, one pair build "
                      f"{r['build_ns_per_sphere']:.0f} ns per sphere)", flush=True)
    command = command_line()
    lines = [f"`{command}` on {cpu}, {time.strftime('%Y-%m-%d')}: medians of "
             f"{args.repeats} alternating runs each; off/on: the median of the repeats' ratios, "
             "on wall and on CPU time; a re-sort and a pair-list build timed alone.", "",
             "| method | case | spheres | numbering | re-sort on (ns/ps) | off (ns/ps) | off/on "
             "| off/on, CPU time | median slot gap of a listed pair, on / off | re-sorts / builds "
             "| one re-sort, one build (ns/sphere) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r['method']} | {r['case']} | {r['spheres']} | {r['numbering']} | "
              f"{r['on']:.1f} | {r['off']:.1f} | {r['ratio']:.3f} | {r['cpu_ratio']:.3f} | "
              f"{r['slot_gap_on']:g} / {r['slot_gap_off']:g} | {r['sorts']} / {r['builds']} | "
              f"{r['resort_ns_per_sphere']:.0f}, {r['build_ns_per_sphere']:.0f} |"
              for r in rows]
    save_report("resort", lines, cpu=cpu, command=command, rows=rows)


if __name__ == "__main__":
    main()
