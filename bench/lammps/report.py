# SPDX-License-Identifier: MIT
"""Write the cross-check's table (csv, md) and plot (png)."""
from __future__ import annotations

import csv
import math
from pathlib import Path

from ..stages import PARTS
from .analysis import OBSERVABLES, UNITS

METHODS = ("gear5", "verlet")
CODES = ("lammps",) + METHODS
GOAL = {"verlet": 5.0, "gear5": 3.0}  # engine speed / LAMMPS speed, per particle-step
Z_AGREE = 3.0  # |z| below this: the two means agree within their statistical errors
SECTIONS = ("Pair", "Neigh", "Comm", "Modify", "Output", "Other")


def _csv_rows(results: list[dict]) -> list[dict]:
    rows = []
    for res in results:
        n = res["spheres"]
        for code in CODES:
            for o in OBSERVABLES:
                e = res["physics"][code][o]
                rows.append({"section": "physics", "spheres": n, "code": code,
                             "quantity": f"{o} [{UNITS[o]}]", "value": e.mean,
                             "error": e.error, "blocks": e.blocks})
            sp = res["speed"][code]
            rows.append({"section": "speed", "spheres": n, "code": code,
                         "quantity": "particle_steps_per_s", "value": sp["particle_steps_per_s"]})
            rows.append({"section": "speed", "spheres": n, "code": code,
                         "quantity": "ns_per_particle_step",
                         "value": 1e9 / sp["particle_steps_per_s"]})
            for r, s in enumerate(sp["all_seconds"]):
                rows.append({"section": "run", "spheres": n, "code": code,
                             "quantity": f"seconds_repeat_{r}", "value": s})
            rows.append({"section": "speed", "spheres": n, "code": code,
                         "quantity": "cpu_particle_steps_per_s",
                         "value": sp["cpu_particle_steps_per_s"]})
        for m in METHODS:
            rows.append({"section": "speed", "spheres": n, "code": m,
                         "quantity": "speed_ratio_vs_lammps", "value": res["ratio"][m]})
            rows.append({"section": "speed", "spheres": n, "code": m,
                         "quantity": "cpu_speed_ratio_vs_lammps", "value": res["cpu_ratio"][m]})
            for o in OBSERVABLES:
                rows.append({"section": "agreement", "spheres": n, "code": m,
                             "quantity": f"z_{o}", "value": res["z"][m][o]})
            rows.append({"section": "physics", "spheres": n, "code": m,
                         "quantity": "exact_collision_rate [1/s]",
                         "value": res["exact_collision_rate"][m]})
        for k, v in res["lammps_sections"].items():
            rows.append({"section": "lammps_breakdown", "spheres": n, "code": "lammps",
                         "quantity": f"{k} [s]", "value": v})
        rows.append({"section": "lammps_breakdown", "spheres": n, "code": "lammps",
                     "quantity": "loop_time [s]", "value": res["lammps_loop_time"]})
        for m, prof in res.get("profile", {}).items():
            for k, v in prof.items():
                unit = "" if k.endswith(("per_step", "per_sphere")) else " [ns/particle-step]"
                rows.append({"section": "engine_profile", "spheres": n, "code": m,
                             "quantity": f"{k}{unit}", "value": v})
    return rows


def _fmt(x: float, err: float | None = None) -> str:
    if err is None or not math.isfinite(err) or err == 0:
        return f"{x:.4g}"
    digits = max(0, -int(math.floor(math.log10(abs(err)))) + 1)
    scale = 10 ** math.floor(math.log10(abs(x))) if x else 1.0
    if abs(scale) < 1e-3 or abs(scale) >= 1e4:
        e = int(math.floor(math.log10(abs(x)))) if x else 0
        m, me = x / 10 ** e, err / 10 ** e
        d = max(0, -int(math.floor(math.log10(abs(me)))) + 1)
        return f"({m:.{d}f} ± {me:.{d}f})e{e}"
    return f"{x:.{digits}f} ± {err:.{digits}f}"


def _markdown(results: list[dict], meta: dict) -> str:
    w, c = meta["workload"], meta["lammps_constants"]
    out = [
        "# Engine vs LAMMPS on the shared straight-channel workload", "",
        f"Command: `{meta['command']}` ({meta['date']}, wall time {meta['wall_time_s']:.0f} s); "
        f"{meta['machine']}, every run pinned to core {meta['core']}; {meta['lammps']}.", "",
        f"Workload: spheres R = {w['radius']} m, rho = {w['density']} kg/m^3 (m = "
        f"{w['mass']:.4g} kg, a 3-D sphere in both codes), straight corridor {w['width']} m wide,"
        f" periodic along y, length = count x pi R^2 / ({w['area_fraction']} x width); "
        f"drive -m A (2 pi f)^2 cos(2 pi f t) along x, A = {w['amplitude']} m, "
        f"f = {w['frequency']} Hz; k_n = {w['k_n']:g} N/m, gamma_n = {w['gamma_n']:g} 1/s, "
        f"k_w = {w['k_w']:g} N/m, gamma_w = 0; no tangential forces, no base friction, 2-D; "
        f"dt = {w['dt']} s; start: seeded random lattice subset, Gaussian velocities "
        f"(sd {w['v0']} m/s). Each run: {meta['warmup']} s warm-up (untimed), then "
        f"{meta['duration']} s timed and sampled; {meta['repeats']} repeats (seeds 0..), codes "
        "alternating.", "",
        f"LAMMPS constants (K = k / sqrt(d R_eff)): pair_style gran/hertz/history "
        f"{c['pair_kn']:.6g} 0 {c['pair_gamma_n']:.6g} 0 0 0 limit_damping (K_n = 2 k_n / d, "
        f"gamma_N = 2 gamma_n / d); fix wall/gran hertz/history {c['wall_kn']:.6g} 0 "
        f"{c['wall_gamma_n']:.6g} 0 0 0 (K_n = sqrt(2) k_w / d).", "",
        "## Physics cross-check", "",
        f"Means ± standard errors (blocks of one drive period, all repeats pooled); z = (LAMMPS - "
        f"engine) / combined error, agreement when |z| < {Z_AGREE:g}. Observables from "
        f"snapshot pairs {meta['burst']} steps apart every {meta['sample_every']} steps, the "
        "same estimator for both codes: KE per sphere along x, y; wall pressure = elastic wall "
        "force / (2 L); collision rate = sphere-sphere contacts begun between A and B, per "
        "second and sphere. 'exact' is the engine's own contact log (finished contacts).", "",
        "| spheres | observable | LAMMPS | gear5 | verlet | z gear5 | z verlet |",
        "|---|---|---|---|---|---|---|"]
    for res in results:
        for o in OBSERVABLES:
            ph = res["physics"]
            cells = [_fmt(ph[k][o].mean, ph[k][o].error) for k in CODES]
            zs = [f"{res['z'][m][o]:+.2f}" + ("" if abs(res["z"][m][o]) < Z_AGREE else " **!**")
                  for m in METHODS]
            out.append(f"| {res['spheres']} | {o} [{UNITS[o]}] | " + " | ".join(cells + zs) + " |")
        ex = res["exact_collision_rate"]
        out.append(f"| {res['spheres']} | collision_rate, engine exact [1/s] | | "
                   f"{ex['gear5']:.4g} | {ex['verlet']:.4g} | | |")
    out += ["", "## Speed (one core each, medians of the repeats)", "",
            "Particle-steps per second (ps/s) of the timed part: LAMMPS's Loop time minus its "
            "Output (dump) section; the engine's sim.run calls. Ratio = median over repeats of "
            "LAMMPS time / engine time of the same repeat; 'CPU' uses each code's own CPU time "
            "instead (LAMMPS: time x its '% CPU use'; engine: process time), which discounts "
            "other processes sharing the core. Goal: "
            + ", ".join(f"{m} >= {g:g}x" for m, g in GOAL.items()) + ".", "",
            "| spheres | LAMMPS [ps/s] | gear5 [ps/s] | verlet [ps/s] | LAMMPS ns/ps | "
            "gear5 ns/ps | verlet ns/ps | gear5 / LAMMPS (CPU) | verlet / LAMMPS (CPU) |",
            "|---|---|---|---|---|---|---|---|---|"]
    for res in results:
        sp = res["speed"]
        ps = [f"{sp[k]['particle_steps_per_s']:.3g}" for k in CODES]
        ns = [f"{1e9 / sp[k]['particle_steps_per_s']:.1f}" for k in CODES]
        ratio = [f"{res['ratio'][m]:.2f}x ({res['cpu_ratio'][m]:.2f}x)"
                 + ("" if min(res["ratio"][m], res["cpu_ratio"][m]) >= GOAL[m] else " below goal")
                 for m in METHODS]
        out.append(f"| {res['spheres']} | " + " | ".join(ps + ns + ratio) + " |")
    left = {m: max(res["subnormals"][m] for res in results) for m in METHODS}
    out += ["", "Subnormal entries left in the engine's state at the end of a run (largest over "
            "runs; they cost about 100x on Intel cores): "
            + ", ".join(f"{m} {k}" for m, k in left.items()) + "."]
    out += ["", "## LAMMPS's timing breakdown (median seconds of the timed run, % of Loop time)",
            "", "| spheres | loop time [s] | " + " | ".join(SECTIONS) + " |",
            "|---|---|" + "---|" * len(SECTIONS)]
    for res in results:
        loop = res["lammps_loop_time"]
        sec = res["lammps_sections"]
        cells = [f"{sec.get(s, 0.0):.3g} ({100 * sec.get(s, 0.0) / loop:.0f} %)" for s in SECTIONS]
        out.append(f"| {res['spheres']} | {loop:.3g} | " + " | ".join(cells) + " |")
    out += ["", "Modify holds LAMMPS's fixes: wall/gran, addforce (the drive, an equal-style "
            "variable evaluated every step), nve/sphere (the integration) and enforce2d."]
    if any("profile" in r for r in results):
        keys = ("step", *PARTS, "rest")
        out += ["", "## Engine's breakdown (ns per particle-step; step: the whole kernel over one "
                "drive period, median of 3; each stage timed alone on the run's states at 4 "
                "phases of the drive, best of 5; bench/stages.py)", "",
                "| spheres | method | " + " | ".join(keys) + " | neighbours / sphere | wall items "
                "/ sphere |", "|---|---|" + "---|" * (len(keys) + 2)]
        for res in results:
            for m, prof in res.get("profile", {}).items():
                cells = [f"{prof[k]:.1f}" if k in prof else "" for k in keys]
                cells += [f"{prof['neighbours_per_sphere']:.2f}",
                          f"{prof['wall_items_per_sphere']:.2f}"]
                out.append(f"| {res['spheres']} | {m} | " + " | ".join(cells) + " |")
        out += ["", "rebuild = one neighbour and wall list build x builds per step; rest = step "
                "minus the stages: force zeroing, the loop around them, the Python call per "
                "chunk, and what the stages cost more in the running kernel than alone on a "
                "frozen state (cache contents, contacts that begin and end). settle = the one "
                "pass of a settle plan (Plan.settle) in place of predict, accelerations, correct "
                "and finish. The workload has no base friction, so no spins stage."]
    return "\n".join(out) + "\n"


def _plot(results: list[dict], path: Path) -> None:
    import matplotlib  # heavy, and only the plot needs it
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # after the backend is chosen
    n = [r["spheres"] for r in results]
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    for code, mark in zip(CODES, ("k^-", "o-", "s-")):
        ax[0].plot(n, [1e9 / r["speed"][code]["particle_steps_per_s"] for r in results], mark,
                   label="LAMMPS" if code == "lammps" else f"engine {code}")
    ax[0].set(xscale="log", xlabel="spheres", ylabel="ns per particle-step (median)",
              title="cost per particle-step, one core")
    ax[0].set_ylim(bottom=0)
    ax[0].legend()
    for m, mark in zip(METHODS, ("o-", "s-")):
        ax[1].plot(n, [r["ratio"][m] for r in results], mark, label=f"{m} (wall time)")
        ax[1].plot(n, [r["cpu_ratio"][m] for r in results], mark[0] + ":", mfc="none",
                   color=ax[1].lines[-1].get_color(), label=f"{m} (CPU time)")
        ax[1].axhline(GOAL[m], ls="--", lw=0.8, color="C0" if m == "gear5" else "C1")
    ax[1].set(xscale="log", xlabel="spheres", ylabel="LAMMPS time / engine time",
              title="engine speed-up (dashed: goals)")
    ax[1].set_ylim(bottom=0)
    ax[1].legend()
    for k, o in enumerate(OBSERVABLES):
        for j, m in enumerate(METHODS):
            ax[2].plot([k + 0.15 * (2 * j - 1)] * len(n), [r["z"][m][o] for r in results],
                       "os"[j], color=f"C{j}", label=m if k == 0 else None)
    ax[2].axhspan(-Z_AGREE, Z_AGREE, color="0.9")
    ax[2].set_xticks(range(len(OBSERVABLES)), OBSERVABLES)
    ax[2].set(ylabel="z = (LAMMPS - engine) / error", title="physics cross-check, all sizes")
    ax[2].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_report(results: list[dict], meta: dict, out: Path) -> list[Path]:
    """Write lammps.csv, lammps.md and lammps.png into ``out``; returns their paths."""
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "lammps.csv", out / "lammps.md", out / "lammps.png"]
    rows = _csv_rows(results)
    with open(paths[0], "w", newline="") as fh:
        wr = csv.DictWriter(fh, ["section", "spheres", "code", "quantity", "value", "error",
                                 "blocks"])
        wr.writeheader()
        for r in rows:
            wr.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    paths[1].write_text(_markdown(results, meta))
    _plot(results, paths[2])
    return paths
