# SPDX-License-Identifier: MIT
"""Calibrate the standard sawtooth cell: passage width w and tooth depth h such that a dense
packing of one cell holds the paper's maximum filling of 21 spheres (docs/model.md,
"Geometry calibration").

R = 6 mm, beta = 72 deg, alpha = 0, shift 0. The count is the one ``sawtooth_twin.engine.packing``
finds (the engine's ``max_per_cell``). Packing fixes the depth for a given passage width, not the
width: each width in ``--widths`` (15-20 mm: the passage must stay wider than a sphere) gets its
own depth. Which width the standard scene uses is decided by the dynamics (config/sweeps/
calibrate_width.yaml: the dilute drift, see docs/reproduction/README.md); ``--standard`` names
it for the plot.

1. coarse scan of the depth (1 mm steps), 2. fine scan (0.1 mm) across the depths that give 21,
with the largest radius at which 21 and 22 spheres fit (how much room 21 has, how far 22 is
from fitting), 3. choose the depth that maximises the smaller of the two margins (ties: the
larger sum).

Run from the repository root:  python bench/calibrate_geometry.py --widths 16 20 --standard 16
Writes docs/geometry/calibration.csv and docs/geometry/packing.png. With ``--redraw`` it only
redraws packing.png from the committed calibration.csv (packing the ``--standard`` width's
chosen cell once, a few seconds).
"""
from __future__ import annotations

import argparse
import csv
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from sawtooth_twin.engine.channels import SawtoothChannel, packing  # noqa: E402
from sawtooth_twin.engine.geometry import build_walls, wall_clearance  # noqa: E402

R = 6e-3  # [m]
BETA = math.radians(72.0)
TARGET = 21
COARSE_DEPTHS = np.arange(22.0, 30.5, 1.0) * 1e-3  # [m]
FINE_STEP = 0.1e-3  # [m]
MARGIN_RESTARTS = 16  # restarts for the max-radius diagnostics

OUT = ROOT / "docs" / "geometry"


def channel(w: float, h: float) -> SawtoothChannel:
    """The standard corridor (10 cells) with passage width w [m] and depth h [m]."""
    return SawtoothChannel(cells=10, passage_width=w, depth=h, alpha=0.0, beta=BETA, shift=0.0)


def pack(ch: SawtoothChannel) -> tuple[np.ndarray, float]:
    """(sites [m], seconds) of the packer for one cell of ``ch``."""
    walls = build_walls(ch, R)
    t0 = time.perf_counter()
    sites = packing.cell_packing(ch, R, lambda p: wall_clearance(ch, walls, p))
    return sites, time.perf_counter() - t0


def row(stage: str, w: float, h: float) -> dict:
    """Pack one geometry; for the target count also the largest radii for n and n + 1."""
    ch = channel(w, h)
    sites, dt = pack(ch)
    n = len(sites)
    r_n = r_n1 = float("nan")
    if stage == "fine" and n == TARGET:
        # Only where the count hits the target: these cost a few seconds each.
        r_n = packing.max_radius(ch, R, n, restarts=MARGIN_RESTARTS) / R
        r_n1 = packing.max_radius(ch, R, n + 1, restarts=MARGIN_RESTARTS) / R
    rec = {"stage": stage, "passage_width_mm": round(w * 1e3, 3), "depth_mm": round(h * 1e3, 3),
           "cell_length_mm": round(ch.cell_length * 1e3, 3), "max_per_cell": n,
           "rmax_n_over_R": round(r_n, 4), "rmax_n_plus_1_over_R": round(r_n1, 4),
           "pack_seconds": round(dt, 2), "chosen": 0}
    extra = (f"  r_max({n})/R = {r_n:.4f}  r_max({n + 1})/R = {r_n1:.4f}"
             if not math.isnan(r_n) else "")
    print(f"[{stage:6s}] w = {w * 1e3:5.1f} mm  h = {h * 1e3:5.2f} mm  L = "
          f"{ch.cell_length * 1e3:6.2f} mm  ->  {n:2d} spheres/cell  ({dt:.1f} s){extra}",
          flush=True)
    return rec


def scan_width(w: float, rows: list[dict]) -> list[dict]:
    """Coarse then fine depth scan at width w [m]; returns the fine rows that give TARGET."""
    coarse = [row("coarse", w, h) for h in COARSE_DEPTHS]
    rows += coarse
    below = [r["depth_mm"] for r in coarse if r["max_per_cell"] < TARGET]
    above = [r["depth_mm"] for r in coarse if r["max_per_cell"] > TARGET]
    if not below or not above or min(below) > min(above):
        return []
    lo = max(d for d in below if d < min(above))  # the count need not be monotonic
    hi = min(d for d in above if d > lo)
    fine = [row("fine", w, h) for h in np.arange(lo + 0.1, hi - 0.05, FINE_STEP * 1e3) * 1e-3]
    rows += fine
    return [r for r in fine if r["max_per_cell"] == TARGET]


def plot(w: float, h: float, sites: np.ndarray, rows: list[dict]) -> None:
    """Left: the chosen cell to scale with its packing; right: max count vs depth."""
    ch = channel(w, h)
    L = ch.cell_length
    walls = build_walls(ch, R)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 6.5), gridspec_kw={"width_ratios": [1, 1.3]})
    a, e, ln = walls.seg_a, walls.seg_e, walls.seg_len
    b = a + ln[:, None] * e
    for p, q in zip(a, b):
        if max(p[1], q[1]) >= -0.3 * L and min(p[1], q[1]) <= 1.3 * L:
            ax.plot([p[0] * 1e3, q[0] * 1e3], [p[1] * 1e3, q[1] * 1e3], "k-", lw=1.5)
    for k, (x, y) in enumerate(sites):
        ax.add_patch(Circle((x * 1e3, y * 1e3), R * 1e3, fc="tab:blue", ec="navy", alpha=0.55))
        ax.text(x * 1e3, y * 1e3, str(k), ha="center", va="center", fontsize=7)
        for img in (-1, 1):  # periodic images in the neighbouring cells
            ax.add_patch(Circle((x * 1e3, (y + img * L) * 1e3), R * 1e3, fc="0.85", ec="0.6",
                                alpha=0.5))
    for y in (0.0, L):
        ax.axhline(y * 1e3, color="tab:red", ls="--", lw=0.8)
    ax.set_xlim(-(w / 2 + h) * 1e3 - 3, (w / 2 + h) * 1e3 + 3)
    ax.set_ylim(-0.3 * L * 1e3, 1.3 * L * 1e3)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm] (channel axis)")
    ax.set_title(f"w = {w * 1e3:.1f} mm, h = {h * 1e3:.1f} mm, L = {L * 1e3:.1f} mm:\n"
                 f"{len(sites)} spheres of R = {R * 1e3:.0f} mm per cell (grey: images)",
                 fontsize=10)

    for wmm in sorted({r["passage_width_mm"] for r in rows}):
        pts = sorted({(r["depth_mm"], r["max_per_cell"]) for r in rows
                      if r["passage_width_mm"] == wmm})
        bx.plot([p[0] for p in pts], [p[1] for p in pts], "o-", ms=3, label=f"w = {wmm:g} mm")
    bx.axhline(TARGET, color="tab:red", ls=":", lw=1, label=f"paper: {TARGET}")
    for r in rows:
        if r["chosen"]:
            bx.plot(r["depth_mm"], r["max_per_cell"], "*", ms=12, color="tab:green")
    bx.axvline(h * 1e3, color="tab:green", ls="--", lw=1,
               label=f"standard: w = {w * 1e3:g} mm, h = {h * 1e3:.1f} mm (stars: each width's)")
    bx.set_xlabel("tooth depth h [mm]")
    bx.set_ylabel("max spheres per cell (packer)")
    bx.grid(alpha=0.3)
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT / "packing.png", dpi=130)
    plt.close(fig)


def margins(r: dict) -> tuple[float, float]:
    """(the smaller, the sum) of the room for 21 and the distance of 22 from fitting."""
    m21, m22 = r["rmax_n_over_R"] - 1.0, 1.0 - r["rmax_n_plus_1_over_R"]
    return round(min(m21, m22), 4), round(m21 + m22, 4)


def read_rows() -> list[dict]:
    """The rows of the committed calibration.csv, with the types :func:`row` gives them."""
    kinds = {"stage": str, "max_per_cell": int, "chosen": int}
    with open(OUT / "calibration.csv", newline="") as fh:
        return [{k: kinds.get(k, float)(v) for k, v in r.items()} for r in csv.DictReader(fh)]


def redraw(standard_mm: float) -> None:
    """packing.png from calibration.csv: the chosen cell of the ``standard_mm`` width."""
    rows = read_rows()
    best = [r for r in rows if r["chosen"] and r["passage_width_mm"] == standard_mm]
    if not best:
        raise SystemExit(f"calibration.csv has no chosen depth for w = {standard_mm:g} mm")
    w, h = best[0]["passage_width_mm"] * 1e-3, best[0]["depth_mm"] * 1e-3
    sites, _ = pack(channel(w, h))
    plot(w, h, sites, rows)
    print(f"wrote {OUT / 'packing.png'} (w = {w * 1e3:g} mm, h = {h * 1e3:g} mm, "
          f"{len(sites)} spheres per cell)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--widths", nargs="+", type=float, default=[16.0, 18.0, 20.0],
                    help="passage widths to calibrate a depth for [mm]")
    ap.add_argument("--standard", type=float, default=16.0,
                    help="the width the standard scene uses, for the plot [mm]")
    ap.add_argument("--redraw", action="store_true",
                    help="only redraw packing.png from the committed calibration.csv")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    if args.redraw:
        redraw(args.standard)
        return
    rows: list[dict] = []
    t0 = time.perf_counter()
    chosen = {}
    for wmm in args.widths:
        candidates = scan_width(wmm * 1e-3, rows)
        if not candidates:
            print(f"w = {wmm:g} mm: no depth gives {TARGET} spheres per cell")
            continue
        # The most robust depth: the smaller of the two margins as large as possible; ties go
        # to the larger total margin.
        best = max(candidates, key=margins)
        best["chosen"] = 1
        chosen[wmm] = best
    if args.standard not in chosen:
        raise SystemExit(f"no depth gives {TARGET} spheres per cell at w = {args.standard:g} mm")
    best = chosen[args.standard]
    w, h = best["passage_width_mm"] * 1e-3, best["depth_mm"] * 1e-3
    sites, dt = pack(channel(w, h))

    with open(OUT / "calibration.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    plot(w, h, sites, rows)

    print()
    print(f"{'stage':6s} {'w [mm]':>7s} {'h [mm]':>7s} {'L [mm]':>7s} {'max/cell':>8s} "
          f"{'rmax(n)/R':>9s} {'rmax(n+1)/R':>11s}")
    for r in rows:
        print(f"{r['stage']:6s} {r['passage_width_mm']:7.1f} {r['depth_mm']:7.2f} "
              f"{r['cell_length_mm']:7.2f} {r['max_per_cell']:8d} {r['rmax_n_over_R']:9.4f} "
              f"{r['rmax_n_plus_1_over_R']:11.4f}{'   <- chosen' if r['chosen'] else ''}")
    for wmm, r in chosen.items():
        print(f"w = {wmm:g} mm: depth {r['depth_mm']:g} mm (margins {margins(r)})")
    print(f"\nstandard: passage_width = {w * 1e3:.1f} mm, depth = {h * 1e3:.1f} mm, "
          f"L = {channel(w, h).cell_length * 1e3:.2f} mm -> {len(sites)} spheres per cell "
          f"(packing {dt:.2f} s; 21 fits up to R x {best['rmax_n_over_R']:.4f}, 22 only up to "
          f"R x {best['rmax_n_plus_1_over_R']:.4f})")
    print(f"wrote {OUT / 'calibration.csv'} and {OUT / 'packing.png'} "
          f"({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
