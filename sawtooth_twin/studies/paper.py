"""The paper's figures from sweep CSVs: ``sawtooth-twin figures``.

Each figure has a sweep spec in ``config/sweeps`` (``fig2``, ``fig4``, ...) whose CSV the
``sweep`` command writes. This module joins every CSV row with its run's scene (by ``run_id``,
through the spec), pools the seeds of each grid point, draws one PNG per figure and writes
``summary.md``: the numbers the paper quotes beside the twin's. It runs nothing: a missing CSV
is reported and its figure skipped.

Conventions: ``drift`` is the paper's transport speed, -<v_y> [m/s] (positive: towards -y, the
paper's drift direction). phi/phi_c = spheres / the channel's capacity (21 per cell for the
standard geometry). A pooled value is the mean over seeds with the standard error across seeds
(the run's own block error when one seed ran).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np
from scipy.stats import linregress

from ..engine.geometry import FACES, channel_geometry
from ..engine.observables import GAMMA_BINS
from ..engine.scene import Scene
from .markdown import row, table
from .plotting import pyplot, save
from .spec import find_spec, load_spec
from .store import read_rows

DILUTE_END = 0.08  # the paper's regime borders in phi/phi_c
JAMMING_START = 0.6
# The numbers the paper states in its text (its figures themselves are not in the source).
PAPER_EXPONENT = (0.6, 0.05)  # cooperative regime, (phi/phi_c)^0.6 +- 0.05
PAPER_GAMMA_OVER_90 = {0.047: "> 60 %", 0.476: "58 %", 0.857: "49 %"}
FACE_DEFINITION = ("the face a side-wall contact ended on is that of the wall item (segment or "
                   "vertex) with the largest overlap in the contact's last step in contact; "
                   "corner: that step overlapped both faces of one pocket (the engine never "
                   "feels a corner vertex from inside the channel)")


@dataclass(frozen=True)
class Run:
    """One ok CSV row with what its scene says: phi = spheres / capacity; passage width [m];
    observed: simulated time after the warm-up [s]."""
    values: dict
    seed: int
    row: dict
    phi: float
    passage_width: float
    observed: float

    def number(self, column: str) -> float:
        """The CSV cell ``column`` as a float (nan when empty)."""
        text = self.row.get(column, "")
        return float(text) if text not in ("", None) else math.nan


@dataclass(frozen=True)
class FaceShare:
    """The side-wall collisions of a grid point that ended on one face: count (summed over
    seeds), fraction of all its collisions, over_90: fraction above 90 deg (mean over seeds)
    and over_90_se."""
    count: int
    fraction: float
    over_90: float
    over_90_se: float


@dataclass
class Point:
    """A grid point with its seeds pooled. drift, drift_se [m/s] (-v_y); contact_duration,
    contact_duration_se [s]; gamma_over_90 [-] and its se; gamma_counts: summed histogram over
    GAMMA_BINS; contact_count: finished collisions per seed; wall_rate: side-wall collisions per
    sphere and simulated second after the warm-up; complete: runs that reached their laps (or
    their fixed duration); passage_width [m]; faces: FaceShare by face name, None when a run
    of the point lacks the per-face columns (a CSV from before they existed); seed_drifts:
    each seed's -<v_y> [m/s]."""
    values: dict
    phi: float
    spheres: int
    seeds: int
    complete: int
    drift: float
    drift_se: float
    contact_count: float
    contact_duration: float
    contact_duration_se: float
    gamma_over_90: float
    gamma_over_90_se: float
    gamma_counts: np.ndarray = field(repr=False)
    wall_rate: float
    passage_width: float
    faces: dict | None = None
    seed_drifts: tuple = ()


def load_runs(spec_name: str, csv_path: str | Path) -> tuple[list[Run], int]:
    """The ok rows of a sweep CSV joined with their scenes, and the number of rows that were
    not ok. Rows whose run_id the spec does not produce (another spec, an integrator
    override) are refused: a figure must come from its own spec."""
    spec = load_spec(find_spec(spec_name))
    rows = read_rows(csv_path)
    tasks = {t.run_id: t for t in spec.tasks()}
    for method, dt in {(r["method"], r["dt"]) for r in rows if r.get("method") and r.get("dt")}:
        tasks.update((t.run_id, t) for t in spec.tasks({"method": method, "dt": float(dt)}))
    runs, failed = [], 0
    for r in rows:
        if r["run_id"] not in tasks:
            raise ValueError(f"{csv_path}: run {r['run_id']} is not a run of spec {spec_name}")
        if r["status"] != "ok":
            failed += 1
            continue
        t = tasks[r["run_id"]]
        scene = Scene.from_dict(t.scene)
        geom = channel_geometry(scene.channel, scene.particles.radius)
        runs.append(Run(dict(t.values), t.seed, r, int(r["spheres"]) / geom.capacity,
                        scene.channel.passage_width, float(r["sim_time"]) - t.length.warmup))
    return runs, failed


def _pooled(values: Sequence[float], own_se: Sequence[float]) -> tuple[float, float]:
    """Mean over seeds and its standard error (the one run's own error for a single seed)."""
    kept = [(x, se) for x, se in zip(values, own_se) if math.isfinite(x)]
    if not kept:
        return math.nan, math.nan
    if len(kept) == 1:
        return float(kept[0][0]), float(kept[0][1])
    v = np.array([x for x, _ in kept])
    return float(v.mean()), float(v.std(ddof=1) / math.sqrt(len(v)))


def pool(runs: Sequence[Run], keys: Sequence[str]) -> list[Point]:
    """One Point per distinct value of ``keys``, in the order of first appearance."""
    groups: dict[tuple, list[Run]] = {}
    for run in runs:
        groups.setdefault(tuple(run.values[k] for k in keys), []).append(run)
    points = []
    for key, group in groups.items():
        drift, drift_se = _pooled([-r.number("drift_speed") for r in group],
                                  [r.number("drift_stderr") for r in group])
        dur, dur_se = _pooled([r.number("contact_duration") for r in group],
                              [r.number("contact_duration_stderr") for r in group])
        g90 = [r.number("gamma_over_90") for r in group]
        gamma_over_90, g90_se = _pooled(g90, [math.nan] * len(group))
        counts = np.sum([json.loads(r.row["gamma_histogram"]) for r in group], axis=0)
        points.append(Point(
            values=dict(zip(keys, key)), phi=float(np.mean([r.phi for r in group])),
            spheres=int(group[0].row["spheres"]), seeds=len(group),
            complete=sum(r.row["stop"] in ("laps", "duration") for r in group),
            drift=drift, drift_se=drift_se,
            contact_count=float(np.mean([r.number("contact_count") for r in group])),
            contact_duration=dur, contact_duration_se=dur_se,
            gamma_over_90=gamma_over_90, gamma_over_90_se=g90_se, gamma_counts=counts,
            wall_rate=float(counts.sum() / sum(int(r.row["spheres"]) * r.observed
                                               for r in group)),
            passage_width=group[0].passage_width, faces=_face_shares(group, int(counts.sum())),
            seed_drifts=tuple(-r.number("drift_speed") for r in group)))
    return points


def _face_shares(group: Sequence[Run], total: int) -> dict | None:
    """FaceShare per face of the runs of one point, or None if a run has no per-face cells."""
    if any(r.row.get(f"wall_collisions_{f}", "") in ("", None) for r in group for f in FACES):
        return None
    out = {}
    for f in FACES:
        n = sum(int(r.row[f"wall_collisions_{f}"]) for r in group)
        share, se = _pooled([r.number(f"gamma_over_90_{f}") for r in group],
                            [math.nan] * len(group))
        out[f] = FaceShare(n, n / total if total else math.nan, share, se)
    return out


def power_law(x: Sequence[float], y: Sequence[float],
              se: Sequence[float]) -> tuple[float, float, float]:
    """Weighted least-squares fit of log y = log c + b log x: (b, its standard error, c).
    Weights are 1 / (se / y)^2, the variance of log y; y must be positive."""
    x, y, se = (np.asarray(a, dtype=float) for a in (x, y, se))
    if len(x) < 3 or np.any(y <= 0):
        return math.nan, math.nan, math.nan
    w = (y / np.where(np.isfinite(se) & (se > 0), se, np.nanmedian(se))) ** 2
    a = np.stack([np.ones_like(x), np.log(x)], axis=1)
    cov = np.linalg.inv(a.T @ (a * w[:, None]))
    coef = cov @ (a.T @ (w * np.log(y)))
    resid = np.log(y) - a @ coef
    # scale by the reduced chi^2 when the scatter exceeds the error bars
    chi2 = float(np.sum(w * resid ** 2) / (len(x) - 2))
    return float(coef[1]), float(math.sqrt(cov[1, 1] * max(1.0, chi2))), float(math.exp(coef[0]))


def line_fit(points: Sequence[Point], lo: float = 0.0,
             hi: float = math.inf) -> tuple[float, float]:
    """The paper's way: a straight line fitted to log -<v_y> against log phi/phi_c over the
    points with lo <= phi <= hi and a positive drift, every point alike (ordinary least
    squares, scipy's linregress): (slope, its standard error)."""
    sel = [p for p in points if lo <= p.phi <= hi and p.drift > 0]
    if len(sel) < 3:
        return math.nan, math.nan
    fit = linregress(np.log([p.phi for p in sel]), np.log([p.drift for p in sel]))
    return float(fit.slope), float(fit.stderr)


def fit_drift(points: Sequence[Point], lo: float = 0.0,
              hi: float = math.inf) -> tuple[float, float, float]:
    """:func:`power_law` of -<v_y> against phi/phi_c over the points with lo <= phi <= hi
    and a positive drift."""
    sel = [p for p in points if lo <= p.phi <= hi and p.drift > 0]
    return power_law([p.phi for p in sel], [p.drift for p in sel], [p.drift_se for p in sel])


# ----------------------------------------------------------------------------- figures

def _mm(v: float) -> str:
    return f"{v * 1e3:.3g}" if math.isfinite(v) else "n/a"


def _errorbar(ax, points: Sequence[Point], x: Callable[[Point], float], y: Callable[[Point], float],
              se: Callable[[Point], float], *, label: str, scale: float = 1e3, **kw) -> Any:
    """One series (matplotlib's ErrorbarContainer returned); points whose runs did not all
    finish their laps get open markers."""
    line = ax.errorbar([x(p) for p in points], [scale * y(p) for p in points],
                       yerr=[scale * se(p) for p in points], capsize=2, label=label, **kw)
    colour = line[0].get_color()
    open_ = [p for p in points if p.complete < p.seeds]
    if open_:
        ax.plot([x(p) for p in open_], [scale * y(p) for p in open_], "o", mfc="white",
                color=colour, zorder=5)
    return line


def _regimes(ax) -> None:
    for b in (DILUTE_END, JAMMING_START):
        ax.axvline(b, ls="--", color="grey", lw=0.8)


@dataclass(frozen=True)
class Regimes:
    """Fig 2's three numbers from a fill series: the dilute slope (exponent of -<v_y> against
    phi/phi_c below DILUTE_END) and the cooperative exponent (DILUTE_END to JAMMING_START),
    each with its standard error, both as the paper fits them (a straight line on the log-log
    plot, every fill alike: ``line_fit``) and weighted by the error bars (``fit_drift``), and
    the fill and drift [m/s] of the maximum."""
    dilute_slope: float
    dilute_slope_se: float
    exponent: float
    exponent_se: float
    weighted_dilute_slope: float
    weighted_dilute_slope_se: float
    weighted_exponent: float
    weighted_exponent_se: float
    max_phi: float
    max_drift: float

    @classmethod
    def of(cls, points: Sequence[Point]) -> "Regimes":
        """The regimes of a fill series."""
        d, d_se = line_fit(points, 0.0, DILUTE_END)
        b, b_se = line_fit(points, DILUTE_END, JAMMING_START)
        wd, wd_se, _ = fit_drift(points, 0.0, DILUTE_END)
        wb, wb_se, _ = fit_drift(points, DILUTE_END, JAMMING_START)
        top = max(points, key=lambda p: p.drift)
        return cls(d, d_se, b, b_se, wd, wd_se, wb, wb_se, top.phi, top.drift)


def figure2(points: list[Point], out: Path) -> tuple[Path, list[str]]:
    """Drift speed against phi/phi_c: the three regimes, the cooperative exponent, the maximum."""
    points = sorted(points, key=lambda p: p.phi)
    coop = [p for p in points if DILUTE_END <= p.phi <= JAMMING_START and p.drift > 0]
    r = Regimes.of(points)
    dilute = [p for p in points if p.phi < DILUTE_END]
    plt = pyplot()
    fig, (ax, lin) = plt.subplots(1, 2, figsize=(12, 4.8))
    pos = [p for p in points if p.drift > 0]
    _errorbar(ax, pos, lambda p: p.phi, lambda p: p.drift, lambda p: p.drift_se,
              label="twin (mean of seeds)", fmt="o-", ms=4)
    if math.isfinite(r.exponent):
        xs = np.array([DILUTE_END, JAMMING_START])
        mid = math.sqrt(DILUTE_END * JAMMING_START)
        at_mid = math.exp(np.mean(np.log([p.drift for p in coop])))  # the lines' common point
        for b, style, label in (
                (r.exponent, "k-", f"line fit (as the paper): exponent {r.exponent:.2f} ± "
                                   f"{r.exponent_se:.2f}"),
                (r.weighted_exponent, "k--", f"weighted by the error bars: "
                                             f"{r.weighted_exponent:.2f} ± "
                                             f"{r.weighted_exponent_se:.2f}"),
                (PAPER_EXPONENT[0], "r:", f"paper: exponent {PAPER_EXPONENT[0]:g}")):
            ax.plot(xs, 1e3 * at_mid * (xs / mid) ** b, style, lw=1.2, label=label)
    ax.set(xscale="log", yscale="log", xlabel="phi / phi_c", ylabel="drift speed -<v_y> [mm/s]",
           title="Fig 2: drift speed against fill (5 Hz, 7.5 mm)")
    _errorbar(lin, points, lambda p: p.phi, lambda p: p.drift, lambda p: p.drift_se,
              label="twin", fmt="o-", ms=4)
    lin.axhline(0, color="k", lw=0.6)
    lin.set(xscale="log", xlabel="phi / phi_c", ylabel="-<v_y> [mm/s]",
            title="linear speed axis (sign visible)")
    for a in (ax, lin):
        _regimes(a)
        a.grid(True, which="both", alpha=0.25)
        a.legend(fontsize=8)
    png = save(fig, out / "fig2_drift_vs_fill.png")
    lines = [
        "## Fig 2: drift speed against phi/phi_c (A = 7.5 mm, f = 5 Hz)", "",
        *table(("phi/phi_c", "spheres", "seeds", "runs done 4 laps", "-<v_y> [mm/s]", "± se"),
               ((f"{p.phi:.3g}", p.spheres, p.seeds, p.complete, _mm(p.drift), _mm(p.drift_se))
                for p in points)), "",
        f"- cooperative regime ({DILUTE_END} to {JAMMING_START}, {len(coop)} fills): exponent "
        f"**{r.exponent:.2f} ± {r.exponent_se:.2f}** fitted as the paper fits (a straight line "
        f"on the log-log plot, every fill alike; paper: {PAPER_EXPONENT[0]:g} ± "
        f"{PAPER_EXPONENT[1]:g}), {r.weighted_exponent:.2f} ± {r.weighted_exponent_se:.2f} "
        "weighted by the error bars; local exponents "
        + ", ".join(f"{lo:g}-{hi:g}: {_local_exponent(coop, lo, hi)}"
                    for lo, hi in ((DILUTE_END, 0.25), (0.25, JAMMING_START))),
        f"- maximum at phi/phi_c = **{r.max_phi:.3g}** ({_mm(r.max_drift)} mm/s; paper: near "
        "0.6)",
        f"- dilute regime (below {DILUTE_END}): -<v_y> from {_mm(min(p.drift for p in dilute))} "
        f"to {_mm(max(p.drift for p in dilute))} mm/s over {len(dilute)} fills, slope "
        f"**{r.dilute_slope:.2f} ± {r.dilute_slope_se:.2f}** (line fit; weighted "
        f"{r.weighted_dilute_slope:.2f} ± {r.weighted_dilute_slope_se:.2f}; paper: flat)"
        if dilute else "- no dilute fills", ""]
    return png, lines


def _local_exponent(points: Sequence[Point], lo: float, hi: float) -> str:
    """:func:`line_fit`'s exponent over lo <= phi <= hi, as text."""
    b, b_se = line_fit(points, lo, hi)
    return f"{b:.2f} ± {b_se:.2f}" if math.isfinite(b) else "n/a"


def figure8(points: list[Point], out: Path) -> tuple[Path, list[str]]:
    """Mean sphere-sphere collision duration against phi/phi_c."""
    points = sorted((p for p in points if math.isfinite(p.contact_duration)),
                    key=lambda p: p.phi)
    coop = [p.contact_duration for p in points if DILUTE_END <= p.phi < JAMMING_START]
    jam = [p for p in points if p.phi >= JAMMING_START]
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    _errorbar(ax, points, lambda p: p.phi, lambda p: p.contact_duration,
              lambda p: p.contact_duration_se, label="twin", fmt="o-", ms=4)
    ax.set(xscale="log", xlabel="phi / phi_c", ylabel="mean collision duration [ms]",
           title="Fig 8: sphere-sphere collision duration (5 Hz, 7.5 mm)")
    _regimes(ax)
    ax.grid(True, which="both", alpha=0.25)
    png = save(fig, out / "fig8_collision_duration.png")
    base = float(np.mean(coop)) if coop else math.nan
    peak = max(jam, key=lambda p: p.contact_duration) if jam else None
    lines = [
        "## Fig 8: mean collision duration against phi/phi_c", "",
        *table(("phi/phi_c", "collisions per seed", "mean duration [ms]", "± se"),
               ((f"{p.phi:.3g}", f"{p.contact_count:.4g}", f"{p.contact_duration * 1e3:.3g}",
                 f"{p.contact_duration_se * 1e3:.2g}") for p in points)), "",
        f"- mean over the cooperative fills: {base * 1e3:.3g} ms; largest in the jamming regime: "
        + (f"{peak.contact_duration * 1e3:.3g} ms at {peak.phi:.3g}, "
           f"**{peak.contact_duration / base:.2f}x** (paper: doubles)" if peak else "n/a"), ""]
    return png, lines


def figure4(points: list[Point], out: Path) -> tuple[Path, list[str]]:
    """Drift speed against the short-face angle alpha (6.4 Hz)."""
    points = sorted(points, key=lambda p: p.values["channel.alpha_deg"])
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    _errorbar(ax, points, lambda p: p.values["channel.alpha_deg"], lambda p: p.drift,
              lambda p: p.drift_se, label="twin", fmt="o-", ms=4)
    ax.axhline(0, color="k", lw=0.6)
    ax.axvline(72, ls="--", color="grey", lw=0.8)
    ax.set(xlabel="alpha [deg] (72 = beta: symmetric teeth)", ylabel="-<v_y> [mm/s]",
           title="Fig 4: drift speed against tooth asymmetry (6.4 Hz, 7.5 mm)")
    ax.grid(True, alpha=0.25)
    png = save(fig, out / "fig4_drift_vs_alpha.png")
    lines = ["## Fig 4: drift speed against alpha (A = 7.5 mm, f = 6.4 Hz)", "",
             *table(("alpha [deg]", "phi/phi_c", "spheres", "-<v_y> [mm/s]", "± se"),
                    ((f"{p.values['channel.alpha_deg']:g}", f"{p.phi:.3g}", p.spheres,
                      _mm(p.drift), _mm(p.drift_se)) for p in points)), ""]
    return png, lines


def figure5(points: list[Point], out: Path) -> tuple[Path, list[str]]:
    """Distribution of the post-collision angle gamma, with the fraction above 90 deg, overall
    and (when the CSV has the per-face columns) by the face each contact ended on."""
    points = sorted(points, key=lambda p: p.phi)
    by_face = [p for p in points if p.faces is not None]
    faces = [f for f in FACES if any(p.faces[f].count for p in by_face)]
    centres = 0.5 * (GAMMA_BINS[1:] + GAMMA_BINS[:-1])
    width = np.diff(GAMMA_BINS)
    plt = pyplot()
    fig, axes = plt.subplots(1, 2 if by_face else 1, figsize=(12, 4.8) if by_face else (6.4, 4.8))
    ax = axes[0] if by_face else axes
    for p in points:
        density = p.gamma_counts / (p.gamma_counts.sum() * width)
        ax.step(centres, density, where="mid",
                label=f"phi/phi_c = {p.phi:.3g}: {100 * p.gamma_over_90:.0f} % above 90 deg")
    ax.axvline(90, ls="--", color="grey", lw=0.8)
    ax.set(xlabel="gamma [deg] (> 90: moving with the drift)", ylabel="P(gamma) [1/deg]",
           title="Fig 5: direction after side-wall collisions (6.4 Hz, 7.5 mm)", xlim=(0, 180))
    ax.grid(True, alpha=0.25)
    ax.legend(fontsize=8)
    if by_face:
        bars = axes[1]
        step = 0.8 / (len(faces) + 1)
        for k, label in enumerate(["all", *faces]):
            xs = np.arange(len(by_face)) + (k - len(faces) / 2) * step
            ys = [p.gamma_over_90 if label == "all" else p.faces[label].over_90
                  for p in by_face]
            se = [p.gamma_over_90_se if label == "all" else p.faces[label].over_90_se
                  for p in by_face]
            bars.bar(xs, 100 * np.nan_to_num(ys), step, yerr=100 * np.nan_to_num(se),
                     capsize=2, label=label, color="k" if label == "all" else None,
                     alpha=0.5 if label == "all" else 0.9)
        bars.set_xticks(range(len(by_face)), [f"{p.phi:.3g}" for p in by_face])
        bars.set(xlabel="phi / phi_c", ylabel="share above 90 deg [%]", ylim=(0, 100),
                 title="by the face the contact ended on")
        bars.grid(True, axis="y", alpha=0.25)
        bars.legend(fontsize=8)
    png = save(fig, out / "fig5_gamma_distribution.png")
    lines = ["## Fig 5: post-collision angle gamma (A = 7.5 mm, f = 6.4 Hz)", "",
             *table(("phi/phi_c", "spheres", "wall collisions", "above 90 deg", "± se (seeds)",
                     "paper"),
                    ((f"{p.phi:.3g}", p.spheres, int(p.gamma_counts.sum()),
                      f"{100 * p.gamma_over_90:.1f} %", f"{100 * p.gamma_over_90_se:.1f} %",
                      min(PAPER_GAMMA_OVER_90.items(), key=lambda kv: abs(kv[0] - p.phi))[1])
                     for p in points)), ""]
    if not by_face:
        return png, lines + ["- by face: this CSV has no per-face columns (it predates them); "
                             "rerun the fig5 sweep into a new CSV for them", ""]
    lines += ["By the face each contact ended on (" + FACE_DEFINITION + "):", "",
              *table(("phi/phi_c", "face", "wall collisions", "of all", "above 90 deg",
                      "± se (seeds)"),
                     ((f"{p.phi:.3g}", f, p.faces[f].count, f"{100 * p.faces[f].fraction:.1f} %",
                       _pct(p.faces[f].over_90), _pct(p.faces[f].over_90_se))
                      for p in by_face for f in faces))]
    if len(by_face) < len(points):
        lines.append(f"- {len(points) - len(by_face)} fills lack the per-face columns")
    return png, lines + [""]


def _pct(x: float) -> str:
    return f"{100 * x:.1f} %" if math.isfinite(x) else "n/a"


def figure6(points: list[Point], out: Path) -> tuple[Path, list[str]]:
    """Drift speed against amplitude for three fills, half the passage width marked."""
    return _amplitude_figure(points, out / "fig6_drift_vs_amplitude.png",
                             "Fig 6: drift speed against amplitude")


def figure6_fine(points: list[Point], out: Path) -> tuple[Path, list[str]]:
    """Fig 6 on a finer amplitude grid with longer runs (spec fig6_fine)."""
    return _amplitude_figure(points, out / "fig6_fine.png",
                             "Fig 6, finer amplitude grid and longer runs")


def _amplitude_figure(points: list[Point], png: Path, title: str) -> tuple[Path, list[str]]:
    """Drift speed against amplitude, one line per fill, half the passage width marked."""
    fills = sorted({p.values["particles.fill"] for p in points})
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    lines = [f"## {title} (f = 5 Hz)", "",
             *table(("phi/phi_c", "A [mm]", "-<v_y> [mm/s]", "± se", "runs done 4 laps"), ())]
    for fill in fills:
        series = sorted((p for p in points if p.values["particles.fill"] == fill),
                        key=lambda p: p.values["drive.amplitude"])
        _errorbar(ax, series, lambda p: 1e3 * p.values["drive.amplitude"], lambda p: p.drift,
                  lambda p: p.drift_se, label=f"phi/phi_c = {series[0].phi:.3g}", fmt="o-", ms=4)
        lines += [row((f"{p.phi:.3g}", f"{1e3 * p.values['drive.amplitude']:g}", _mm(p.drift),
                       _mm(p.drift_se), f"{p.complete}/{p.seeds}")) for p in series]
        top = max(series, key=lambda p: p.drift)
        lines.append(row(("", f"maximum at **{1e3 * top.values['drive.amplitude']:g} mm**", "",
                          "", "")))
    half = 0.5 * points[0].passage_width * 1e3
    ax.axvline(half, ls="--", color="grey", lw=0.8)
    ax.annotate("half the passage width", (half, 0), textcoords="offset points", xytext=(3, 5),
                fontsize=7, color="grey")
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xlabel="amplitude A [mm]", ylabel="-<v_y> [mm/s]", title=f"{title} (5 Hz)")
    ax.grid(True, alpha=0.25)
    ax.legend(fontsize=8)
    return save(fig, png), lines + [
        "", f"- half the passage width: {half:g} mm", ""]


def figure7(points: list[Point], out: Path) -> tuple[Path, list[str]]:
    """Drift speed against phi/phi_c for each wall shift d/L."""
    shifts = sorted({p.values["channel.shift"] for p in points})
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    by_shift = {}
    for s in shifts:
        series = sorted((p for p in points if p.values["channel.shift"] == s), key=lambda p: p.phi)
        pos = [p for p in series if p.drift > 0]
        _errorbar(ax, pos, lambda p: p.phi, lambda p: p.drift, lambda p: p.drift_se,
                  label=f"d/L = {s:g}", fmt="o-", ms=4)
        by_shift[s] = {p.values["particles.count"]: p for p in series}
    ax.set(xscale="log", yscale="log", xlabel="phi / phi_c", ylabel="-<v_y> [mm/s]",
           title="Fig 7: shifted side walls (5 Hz, 7.5 mm)")
    _regimes(ax)
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=8)
    png = save(fig, out / "fig7_drift_vs_shift.png")
    counts = sorted({c for t in by_shift.values() for c in t})
    lines = ["## Fig 7: drift speed against wall shift d/L (A = 7.5 mm, f = 5 Hz)", "",
             "-<v_y> [mm/s] (± se) by sphere count and d/L; last column: d/L = "
             f"{shifts[-1]:g} over d/L = {shifts[0]:g}", "",
             *table(("spheres", *(f"d/L = {s:g}" for s in shifts), "gain"), ())]
    for c in counts:
        cells = [f"{_mm(by_shift[s][c].drift)} ± {_mm(by_shift[s][c].drift_se)}"
                 if c in by_shift[s] else "" for s in shifts]
        a, b = by_shift[shifts[0]].get(c), by_shift[shifts[-1]].get(c)
        gain = f"{b.drift / a.drift:.3g}" if a and b and a.drift > 0 else "n/a"
        lines.append(row((c, *cells, gain)))
    exps = [f"d/L = {s:g}: {_local_exponent(list(by_shift[s].values()), 0.0, math.inf)}"
            for s in shifts]
    return png, lines + ["", "- exponent of -<v_y> against phi/phi_c over all fills: "
                         + "; ".join(exps), ""]


def undamped(points: list[Point], out: Path) -> tuple[Path, list[str]]:
    """Dilute drift with and without contact damping."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    lines = ["## Dilute regime without dissipation (A = 7.5 mm, f = 5 Hz, 300 s)", "",
             *table(("spheres", "phi/phi_c", "damping", "-<v_y> [mm/s]", "± se",
                     "wall collisions"), ())]
    for damped in (True, False):
        series = sorted((p for p in points if (p.values["contacts.particle.gamma_n"] > 0)
                         == damped), key=lambda p: p.phi)
        _errorbar(ax, series, lambda p: p.phi, lambda p: p.drift, lambda p: p.drift_se,
                  label="standard damping" if damped else "gamma_n = gamma_nw = 0 (e = 1)",
                  fmt="o-", ms=4)
        lines += [row((p.spheres, f"{p.phi:.3g}", "standard" if damped else "none",
                       _mm(p.drift), _mm(p.drift_se), int(p.gamma_counts.sum())))
                  for p in series]
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xscale="log", xlabel="phi / phi_c", ylabel="-<v_y> [mm/s]",
           title="Dilute drift with and without damping (5 Hz)")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=8)
    return save(fig, out / "undamped_dilute.png"), lines + [""]


def calibration(points: list[Point], out: Path) -> tuple[Path, list[str]]:
    """Dilute drift against the sphere count for each calibrated passage width."""
    widths = sorted({p.values["channel.passage_width"] for p in points})
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    lines = ["## Table I read literally: the dilute drift in the two cells holding 21 spheres "
             "(A = 7.5 mm, f = 5 Hz, 100-300 s)", "",
             *table(("w [mm]", "h [mm]", "spheres", "-<v_y> [mm/s]", "± se",
                     "wall collisions per sphere and second"), ())]
    for w in widths:
        series = sorted((p for p in points if p.values["channel.passage_width"] == w),
                        key=lambda p: p.spheres)
        h = series[0].values["channel.depth"]
        _errorbar(ax, series, lambda p: p.spheres, lambda p: p.drift, lambda p: p.drift_se,
                  label=f"w = {w * 1e3:g} mm, h = {h * 1e3:g} mm", fmt="o-", ms=4)
        lines += [row((f"{w * 1e3:g}", f"{h * 1e3:g}", p.spheres, _mm(p.drift),
                       _mm(p.drift_se), f"{p.wall_rate:.3g}")) for p in series]
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xscale="log", xlabel="spheres in the 10-cell channel (210 = full)",
           ylabel="-<v_y> [mm/s]", title="Table I literally: dilute drift in two cells")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=8)
    return save(fig, out / "calibrate_width.png"), lines + [""]


STUCK_DRIFT = 1e-4  # [m/s]: a run slower than this moved under half a cell (78 mm) in 300 s


def dilute_calibration(points: list[Point], out: Path) -> tuple[Path, list[str]]:
    """The dilute drift against the wall restitution, one line per sphere count, each seed
    shown; a seed below STUCK_DRIFT counts as stuck in a wall orbit."""
    counts = sorted({p.values["particles.count"] for p in points})
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    by_e: dict[float, dict[int, Point]] = {}
    for c in counts:
        series = sorted((p for p in points if p.values["particles.count"] == c),
                        key=lambda p: p.values["contacts.wall.restitution"])
        e = [p.values["contacts.wall.restitution"] for p in series]
        bars = _errorbar(ax, series, lambda p: p.values["contacts.wall.restitution"],
                         lambda p: p.drift, lambda p: p.drift_se,
                         label=f"{c} sphere{'s' * (c > 1)} (phi/phi_c = {series[0].phi:.3g})",
                         fmt="o-", ms=4)
        for x, p in zip(e, series):
            ax.plot([x] * len(p.seed_drifts), [1e3 * d for d in p.seed_drifts], ".",
                    color=bars[0].get_color(), alpha=0.5, ms=3)
            by_e.setdefault(x, {})[c] = p
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xlabel="wall restitution e_w at 0.1 m/s", ylabel="-<v_y> [mm/s]",
           title="Dilute drift against e_w (16 mm cell; dots: seeds)")
    ax.grid(True, alpha=0.25)
    ax.legend(fontsize=8)
    png = save(fig, out / "calibrate_dilute.png")
    lines = ["## The dilute drift against the wall restitution (16 mm cell, A = 7.5 mm, "
             "f = 5 Hz)", "",
             f"-<v_y> [mm/s] ± se over seeds; in brackets the seeds slower than "
             f"{_mm(STUCK_DRIFT)} mm/s (stuck in a wall orbit)", "",
             *table(("e_w", *(f"{c} sphere{'s' * (c > 1)}" for c in counts)), ())]
    for x in sorted(by_e):
        cells = []
        for c in counts:
            p = by_e[x].get(c)
            if p is None:
                cells.append("")
                continue
            stuck = sum(abs(d) < STUCK_DRIFT for d in p.seed_drifts)
            cells.append(f"{_mm(p.drift)} ± {_mm(p.drift_se)} ({stuck}/{p.seeds})")
        lines.append(row((f"{x:g}", *cells)))
    return png, lines + [""]


def figure2_calibration(series: Mapping[str, list[Point]], out: Path) -> tuple[Path, list[str]]:
    """Fig 2 for each calibration candidate (CALIBRATION: label -> points), and Fig 2's three
    numbers against the wall restitution e_w: what the calibration rests on."""
    regimes = {label: Regimes.of(points) for label, points in series.items()}
    walls = sorted((_wall_e(label), label) for label in series if _wall_e(label) is not None)
    plt = pyplot()
    fig, axes = plt.subplots(1, 4, figsize=(18, 4.4))
    for label, points in series.items():
        ax = axes[0] if _wall_e(label) is not None else axes[1]
        pos = sorted((p for p in points if p.drift > 0), key=lambda p: p.phi)
        _errorbar(ax, pos, lambda p: p.phi, lambda p: p.drift, lambda p: p.drift_se,
                  label=label, fmt="o-", ms=3)
    for ax, title in zip(axes[:2], ("the wall restitution e_w (16 mm cell)",
                                    "the cell and the spheres, at e_w = 0.65")):
        ax.set(xscale="log", yscale="log", xlabel="phi / phi_c", ylabel="-<v_y> [mm/s]",
               title=f"Fig 2 against {title}")
        _regimes(ax)
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=7)
    es = [e for e, _ in walls]
    r = [regimes[label] for _, label in walls]
    axes[2].errorbar(es, [x.dilute_slope for x in r], [x.dilute_slope_se for x in r], fmt="o-",
                     capsize=2, label="dilute slope (paper: flat)")
    axes[2].errorbar(es, [x.exponent for x in r], [x.exponent_se for x in r], fmt="s-",
                     capsize=2, label="cooperative exponent")
    axes[2].axhspan(PAPER_EXPONENT[0] - 0.1, PAPER_EXPONENT[0] + 0.1, color="r", alpha=0.12,
                    label="paper's exponent 0.6 +- 0.1")
    axes[2].axhspan(-0.2, 0.2, color="grey", alpha=0.12, label="|slope| <= 0.2")
    axes[2].set(xlabel="wall restitution e_w at 0.1 m/s", ylabel="exponent",
                title="Fig 2's exponents against e_w")
    axes[3].plot(es, [x.max_phi for x in r], "o-")
    axes[3].axhspan(0.5, 0.7, color="r", alpha=0.12, label="paper: near 0.6")
    axes[3].set(xlabel="wall restitution e_w at 0.1 m/s", ylabel="phi / phi_c of the maximum",
                title="Fig 2's maximum against e_w", ylim=(0, 1.05))
    for ax in axes[2:]:
        ax.grid(True, alpha=0.25)
        ax.legend(fontsize=7)
    png = save(fig, out / "fig2_calibration.png")
    lines = ["## Calibration: Fig 2 for each candidate reading of Table I", "",
             "Dilute slope: exponent of -<v_y> against phi/phi_c below "
             f"{DILUTE_END}; cooperative exponent: {DILUTE_END} to {JAMMING_START} (paper: "
             f"flat, and {PAPER_EXPONENT[0]:g} ± {PAPER_EXPONENT[1]:g}).", "",
             "Both fitted as the paper fits (a straight line on the log-log plot, every fill "
             "alike); the weighted cooperative exponent weights each fill by its error bar.", "",
             *table(("candidate", "dilute slope", "-<v_y> of 1 sphere [mm/s]",
                     "cooperative exponent", "weighted", "maximum at phi/phi_c",
                     "-<v_y> at the maximum [mm/s]"), ())]
    for label, points in series.items():
        x = regimes[label]
        one = min(points, key=lambda p: p.spheres)
        lines.append(row((label, f"{x.dilute_slope:.2f} ± {x.dilute_slope_se:.2f}",
                          f"{_mm(one.drift)} ± {_mm(one.drift_se)}",
                          f"{x.exponent:.2f} ± {x.exponent_se:.2f}",
                          f"{x.weighted_exponent:.2f} ± {x.weighted_exponent_se:.2f}",
                          f"{x.max_phi:.3g}", _mm(x.max_drift))))
    return png, lines + [""]


def _wall_e(label: str) -> float | None:
    """The wall restitution of a CALIBRATION label of the e_w series ('e_w = 0.5, ...')."""
    head = label.split(",")[0]
    return float(head.split("=")[1]) if head.startswith("e_w =") else None


def integrator_check(gear5: list[Point], verlet: list[Point]) -> list[str]:
    """The figures' fast integrator against the paper's, fill by fill (no plot)."""
    lines = ["## The figures' integrator (verlet, 2e-4 s) against the paper's (gear5, 1e-5 s)",
             "", *table(("spheres", "-<v_y> gear5 [mm/s]", "verlet", "difference / se",
                         "collision duration gear5 [ms]", "verlet"), ())]
    by = {p.values["particles.count"]: p for p in verlet}
    for g in sorted(gear5, key=lambda p: p.spheres):
        v = by.get(g.values["particles.count"])
        if v is None:
            continue
        z = (v.drift - g.drift) / math.hypot(v.drift_se, g.drift_se)
        lines.append(row((g.spheres, f"{_mm(g.drift)} ± {_mm(g.drift_se)}",
                          f"{_mm(v.drift)} ± {_mm(v.drift_se)}", f"{z:+.2f}",
                          f"{g.contact_duration * 1e3:.4g}", f"{v.contact_duration * 1e3:.4g}")))
    return lines + [""]


# ----------------------------------------------------------------------------- the command

PLOTS: Mapping[str, tuple[str, Sequence[str], Callable]] = {
    # figure: (spec and CSV stem, pooled keys, drawing function)
    "fig2": ("fig2", ("particles.count",), figure2),
    "fig8": ("fig2", ("particles.count",), figure8),
    "fig4": ("fig4", ("channel.alpha_deg",), figure4),
    "fig5": ("fig5", ("particles.fill",), figure5),
    "fig6": ("fig6", ("particles.fill", "drive.amplitude"), figure6),
    "fig6_fine": ("fig6_fine", ("particles.fill", "drive.amplitude"), figure6_fine),
    "fig7": ("fig7", ("channel.shift", "particles.count"), figure7),
    "undamped": ("undamped", ("particles.count", "contacts.particle.gamma_n",
                              "contacts.wall.restitution"), undamped),
    "calibrate_width": ("calibrate_width", ("channel.passage_width", "channel.depth",
                                            "particles.count"),
                        calibration),
    "calibrate_dilute": ("calibrate_dilute", ("contacts.wall.restitution", "particles.count"),
                         dilute_calibration),
}
# Fig 2 of each calibration candidate: label -> (CSV stem, {swept key: value} selecting its runs).
# Labels starting "e_w = " form the wall series (16 mm cell, Table I's spheres).
CALIBRATION: Mapping[str, tuple[str, Mapping[str, Any]]] = {
    "e_w = 0.09, Table I literally (paper_table1)": ("fig2_table1", {}),
    "e_w = 0.3": ("calibrate_restitution", {"contacts.wall.restitution": 0.3}),
    "e_w = 0.5": ("calibrate_restitution", {"contacts.wall.restitution": 0.5}),
    "e_w = 0.65, the standard": ("fig2", {}),
    "e_w = 0.8": ("calibrate_restitution", {"contacts.wall.restitution": 0.8}),
    "20 mm cell (h = 23.7 mm), e_w = 0.65": ("calibrate_others",
                                             {"channel.passage_width": 0.020}),
    "spheres e = 0.9 (steel on steel), e_w = 0.65": ("calibrate_others",
                                                     {"channel.passage_width": 0.016}),
    "20 mm cell, Table I literally (the previous standard)": ("fig2_w20_table1", {}),
}
FIGURES = (*PLOTS, "fig2_calibration", "integrator_check")


def make_figures(data: str | Path, out: str | Path | None = None, *,
                 only: Sequence[str] | None = None) -> tuple[list[Path], list[str]]:
    """Every figure whose CSV is in ``data`` (``<spec>.csv``): the PNGs written to ``out``
    (default: ``data``) and the lines of summary.md."""
    data = Path(data)
    out = Path(out) if out is not None else data
    out.mkdir(parents=True, exist_ok=True)
    pngs, lines = [], ["# The paper's figures: the twin's numbers", "",
                       "Written by `sawtooth-twin figures` from the sweep CSVs in this folder; "
                       "-<v_y> is the drift towards -y (the paper's direction), mean over seeds "
                       "± its standard error across seeds. Open markers in the plots: some runs "
                       "of that point stopped at max_duration before four laps.", ""]
    cache: dict[str, tuple[list[Run], int]] = {}
    for name in [n for n in (only or PLOTS) if n in PLOTS]:
        stem, keys, draw = PLOTS[name]
        csv_path = data / f"{stem}.csv"
        if not csv_path.exists():
            lines += [f"## {name}: no {csv_path.name} (run `sawtooth-twin sweep {stem} --out "
                      f"{csv_path}`)", ""]
            continue
        runs, failed = _cached(cache, stem, data)
        png, part = draw(pool(runs, keys), out)
        pngs.append(png)
        wall = sum(r.number("wall_time") + r.number("setup_time") for r in runs)
        lines += part + [f"- {len(runs)} runs ok, {failed} not ok; {wall / 60:.3g} min of run "
                         f"time (one core) in {csv_path.name}; plot: [{png.name}]({png.name})",
                         ""]
    if (only is None or "fig2_calibration" in only) and all(
            (data / f"{stem}.csv").exists() for stem, _ in CALIBRATION.values()):
        series = {label: pool([r for r in _cached(cache, stem, data)[0]
                               if all(r.values[k] == v for k, v in select.items())],
                              ("particles.count",))
                  for label, (stem, select) in CALIBRATION.items()}
        png, part = figure2_calibration(series, out)
        pngs.append(png)
        lines += part + [f"- plot: [{png.name}]({png.name})", ""]
    checks = [data / f"integrator_check_{m}.csv" for m in ("gear5", "verlet")]
    if (only is None or "integrator_check" in only) and all(c.exists() for c in checks):
        gear5, verlet = (pool(load_runs("integrator_check", c)[0], ("particles.count",))
                         for c in checks)
        lines += integrator_check(gear5, verlet)
    (out / "summary.md").write_text("\n".join(lines))
    return pngs, lines


def _cached(cache: dict, stem: str, data: Path) -> tuple[list[Run], int]:
    if stem not in cache:
        cache[stem] = load_runs(stem, data / f"{stem}.csv")
    return cache[stem]
