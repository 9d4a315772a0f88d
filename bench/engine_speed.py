# SPDX-License-Identifier: MIT
"""Engine speed: particle-steps per second and real-time factor (compile and start-up times:
``bench/startup.py``, which ``make bench`` runs next).

Usage (from the repository root):
    .venv/bin/python bench/engine_speed.py [--quick] [--seconds S] [--repeats K]

Measures, on one core, (1) the standard scene (fill 0.6, 126 spheres) with gear5 and verlet,
(2) the cost per particle-step from 100 to 10,000 spheres (the standard channel with more
cells), (3) where the time goes: the same state run with one term compiled out at a time,
the running kernel's stages counted in CPU cycles (a profile plan, kernels/cycles.py), and
each stage of the step timed alone on the standard state (bench/stages.py),
(4) whether this CPU pays for subnormal numbers: the standard scene with gear5 run once more with
the kernel's FTZ/DAZ bits off (kernels/fpenv.py), and the count of subnormal entries left in
the state after the standard runs (0: the flush works), and (5) what the spatial re-sort
saves: the standard scene with gear5 once more without it (engine/ordering.py; bench/resort.py
measures it at the workload sizes too). Runs of different
variants alternate and each figure is the median of the repeats (the machine is shared and
noisy). Prints and records the CPU model. Writes docs/benchmarks/engine_speed.{csv,md,png}.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench.cpu import cpu_model  # noqa: E402
from bench.stages import PARTS, stage_seconds  # noqa: E402
from sawtooth_twin import Scene, Simulator  # noqa: E402
from sawtooth_twin.engine.kernels.cycles import counter_hz  # noqa: E402
from sawtooth_twin.resources import find_scene  # noqa: E402

OUT = ROOT / "docs" / "benchmarks"


def standard(method: str = "gear5", cells: int = 10, fill: float = 0.6) -> Scene:
    scene = Scene.from_yaml(find_scene("standard"))
    integ = dataclasses.replace(scene.integrator, method=method)
    channel = dataclasses.replace(scene.channel, cells=cells)
    particles = dataclasses.replace(scene.particles, fill=fill)
    return scene.with_changes(integrator=integ, channel=channel, particles=particles)


def warmed(scene: Scene, warmup: float, **options) -> Simulator:
    sim = Simulator(scene, **options)
    sim.run(warmup)  # leave the lattice start: measure a shaken, mixed state
    return sim


def time_run(sim: Simulator, seconds: float) -> float:
    t0 = time.perf_counter()
    sim.run(seconds)
    return time.perf_counter() - t0


def measure(variants: dict[str, Simulator], seconds: float, repeats: int) -> dict[str, float]:
    """Median wall time per simulated second of each variant, runs interleaved."""
    times = {k: [] for k in variants}
    for _ in range(repeats):
        for name, sim in variants.items():
            times[name].append(time_run(sim, seconds) / seconds)
    return {k: statistics.median(v) for k, v in times.items()}


def speed_row(section: str, variant: str, n: int, per_s: float, dt: float) -> dict:
    """A result row from the wall time per simulated second ``per_s`` of n spheres at dt."""
    return {"section": section, "variant": variant, "spheres": n,
            "particle_steps_per_s": n / per_s / dt, "real_time_factor": 1.0 / per_s,
            "ns_per_particle_step": per_s * dt / n * 1e9}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=1.0, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--quick", action="store_true", help="fewer sizes, shorter runs")
    args = ap.parse_args()
    seconds = 0.2 if args.quick else args.seconds
    OUT.mkdir(parents=True, exist_ok=True)
    rows = []
    cpu = cpu_model()
    print(f"CPU: {cpu}", flush=True)

    print("== standard scene, fill 0.6", flush=True)
    sims = {m: warmed(standard(m), 0.5) for m in ("gear5", "verlet")}
    variants = {**sims, "gear5, FTZ/DAZ off": warmed(standard("gear5"), 0.5,
                                                     flush_subnormals=False),
                "gear5, re-sort off": warmed(standard("gear5"), 0.5, resort=False)}
    n = sims["gear5"].scene.particles.count
    for m, per_s in measure(variants, seconds, args.repeats).items():
        rows.append(speed_row("standard", m, n, per_s, variants[m].dt))
        print(f"  {m:18s} {n} spheres: {1 / per_s:6.2f} x real time, "
              f"{n / per_s / variants[m].dt:.3g} particle-steps/s", flush=True)
    left = {m: sum(sim.state.subnormal_counts().values()) for m, sim in variants.items()}
    print("  subnormal entries in the state after the runs: "
          + ", ".join(f"{m} {k}" for m, k in left.items()), flush=True)

    print("== where the time goes (gear5, standard state, one term compiled out)", flush=True)
    base = sims["gear5"]
    variants = {"full": base}
    for flag in ("observe", "pairs", "walls", "base"):
        # the kernel without that term, continuing from the same state
        sim = Simulator(standard("gear5"), plan=dataclasses.replace(base.plan, **{flag: False}))
        sim.set_state(base.state)
        variants[f"without {flag}"] = sim
    for name, per_s in measure(variants, seconds / 2, args.repeats).items():
        rows.append(speed_row("ablation", name, n, per_s, base.dt))
        print(f"  {name:16s} {per_s * base.dt / n * 1e9:6.1f} ns per particle-step", flush=True)

    print("== the running kernel's stages (standard state, cycle counters: Plan.profile)",
          flush=True)
    hz = counter_hz()
    for m, sim in sims.items():
        prof = Simulator(standard(m), plan=dataclasses.replace(sim.plan, profile=True))
        prof.set_state(sim.state)
        t0 = time.perf_counter()
        prof.run(seconds)
        wall = time.perf_counter() - t0
        per_step = 1e9 / (prof.step_count - sim.step_count) / n  # [ns per particle-step]
        stages = {k: v / hz * per_step for k, v in prof.stage_cycles.items() if v}
        stages["sum"] = sum(stages.values())
        stages["clock"] = wall * per_step  # the profile kernel's own time, counters included
        for k, v in stages.items():
            rows.append({"section": f"running {m}", "variant": k, "spheres": n,
                         "ns_per_particle_step": v})
        print(f"  {m:7s} " + ", ".join(f"{k} {v:.1f}" for k, v in stages.items())
              + " ns per particle-step", flush=True)

    print("== each stage alone (standard state, bench/stages.py)", flush=True)
    for m, sim in sims.items():
        stages = {k: v / n * 1e9 for k, v in stage_seconds(
            sim, calls=500 if args.quick else 3000, repeats=args.repeats).items()}
        step = next(r["ns_per_particle_step"] for r in rows
                    if r["section"] == "standard" and r["variant"] == m)
        stages["rebuild"] *= int(sim.neighbours.builds[0]) / sim.step_count  # per step
        stages["rest"] = step - sum(stages.get(k, 0.0) for k in PARTS)
        for k, v in stages.items():
            rows.append({"section": f"stages {m}", "variant": k, "spheres": n,
                         "ns_per_particle_step": v})
        print(f"  {m:7s} " + ", ".join(f"{k} {v:.1f}" for k, v in stages.items())
              + " ns per particle-step", flush=True)

    print("== scaling (gear5 and verlet, fill 0.6)", flush=True)
    cell_counts = [8, 40, 160] if args.quick else [8, 20, 40, 80, 200, 400, 800]
    for cells in cell_counts:
        sims = {m: warmed(standard(m, cells=cells), 0.2) for m in ("gear5", "verlet")}
        k = sims["gear5"].scene.particles.count
        span = seconds * min(1.0, 400 / k)
        for m, per_s in measure(sims, span, max(3, args.repeats // 2)).items():
            rows.append(speed_row("scaling", m, k, per_s, sims[m].dt))
            print(f"  {m:7s} {k:6d} spheres: {per_s * sims[m].dt / k * 1e9:6.1f} ns per "
                  f"particle-step", flush=True)

    write(rows, cpu=cpu, subnormals_left=left, command=" ".join(
        [".venv/bin/python", "bench/engine_speed.py", *sys.argv[1:]]))


def write(rows: list[dict], *, cpu: str, subnormals_left: dict[str, int], command: str) -> None:
    keys = ["section", "variant", "spheres", "particle_steps_per_s", "real_time_factor",
            "ns_per_particle_step", "cold_s", "warm_s"]
    with open(OUT / "engine_speed.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})
    lines = [f"`{command}` on {cpu}, {time.strftime('%Y-%m-%d')}; subnormal entries in the "
             "state after the standard runs: "
             + ", ".join(f"{m} {k}" for m, k in subnormals_left.items()) + ".", "",
             "| section | variant | spheres | particle-steps/s | x real time | ns/particle-step |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        if r["section"] == "compile":  # rows of reports before bench/startup.py
            lines.append(f"| compile | {r['variant']} | {r['spheres']} | cold {r['cold_s']:.1f} s"
                         f" | from cache {r['warm_s']:.2f} s | |")
        elif r["section"].startswith(("stages", "running")):
            lines.append(f"| {r['section']} | {r['variant']} | {r['spheres']} | | | "
                         f"{r['ns_per_particle_step']:.1f} |")
        else:
            lines.append(f"| {r['section']} | {r['variant']} | {r['spheres']} | "
                         f"{r['particle_steps_per_s']:.3g} | {r['real_time_factor']:.2f} | "
                         f"{r['ns_per_particle_step']:.1f} |")
    (OUT / "engine_speed.md").write_text("\n".join(lines) + "\n")
    (OUT / "engine_speed.json").write_text(json.dumps(
        {"cpu": cpu, "command": command, "subnormals_left": subnormals_left, "rows": rows},
        indent=1))
    plot(rows, cpu)
    print(f"wrote {OUT}/engine_speed.csv, .md, .png")


def plot(rows: list[dict], cpu: str) -> None:
    import matplotlib  # heavy, and only the plot needs it
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # after the backend is chosen
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for m, mark in (("gear5", "o-"), ("verlet", "s-")):
        pts = sorted((r["spheres"], r["ns_per_particle_step"]) for r in rows
                     if r["section"] == "scaling" and r["variant"] == m)
        if pts:
            ax[0].plot(*zip(*pts), mark, label=m)
    ax[0].set_xscale("log")
    ax[0].set_ylim(bottom=0)
    ax[0].set_xlabel("spheres")
    ax[0].set_ylabel("ns per particle-step (median)")
    ax[0].set_title("cost per particle-step, standard channel, fill 0.6")
    ax[0].legend()
    abl = [r for r in rows if r["section"] == "ablation"]
    ax[1].barh([r["variant"] for r in abl], [r["ns_per_particle_step"] for r in abl])
    ax[1].set_xlabel("ns per particle-step (median)")
    ax[1].set_title("gear5, 126 spheres: one term compiled out")
    fig.suptitle(cpu, fontsize=9)
    fig.tight_layout()
    fig.savefig(OUT / "engine_speed.png", dpi=120)


if __name__ == "__main__":
    main()
