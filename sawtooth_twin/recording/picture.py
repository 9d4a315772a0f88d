# SPDX-License-Identifier: MIT
"""One frame of a twin recording drawn as a picture (PNG): ``sawtooth-twin picture``.

The frame is the recorded ``particles/cloud`` message at the simulated time asked for (the last
one at or before it; default: the last of the file), drawn to scale: every sphere a disc of the
recorded radius, the tracers in their own colour, the sawtooth walls and cell boundaries from
the recorded ``channel/markers``. The channel's axis runs left to right (the spheres drift to
the left, towards -y). Everything comes from the recording (the metadata's radius and
namespace), so the picture shows what the twin published, not a new simulation. A recording cut
short by a kill is drawn from its complete chunks, as every reader here does.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import msg_adapters as ma

from ..ros.interface import TOPICS
from .reader import RecordingError, open_recording

SPHERE_COLOUR = "#8a9bb0"  # steel
TRACER_COLOUR = "#e07b20"
WALL_COLOUR = "black"
CELL_COLOUR = "0.75"


@dataclass(frozen=True)
class Picture:
    """What was drawn: the PNG, the frame's simulated time [s], spheres and tracers, the
    drift speed [m/s] recorded up to that frame (NaN before the first), and the reader's count
    of damaged parts skipped ('' or '; N damaged parts skipped ...')."""
    png: Path
    time: float
    spheres: int
    tracers: int
    drift: float
    note: str = ""


def draw_frame(mcap_path: str | Path, png: str | Path, *, at: float | None = None,
               dpi: int = 130) -> Picture:
    """Draw the frame of ``mcap_path`` at simulated time ``at`` [s] (default: the last) into
    ``png``; RecordingError naming the file for a recording without the twin's topics or
    without a frame at or before ``at``."""
    if at is not None and not (math.isfinite(at) and at >= 0):
        raise RecordingError(f"time {at!r} s: allowed a finite number >= 0")
    png = Path(png)
    if not png.parent.is_dir():
        raise RecordingError(f"cannot write {png}: no directory {png.parent}")
    with open_recording(mcap_path) as rec:
        meta = rec.metadata()
        ns = meta.get("namespace", "").rstrip("/")  # the root namespace is "/"
        try:
            radius = float(meta["radius"])
        except (KeyError, ValueError):
            raise RecordingError(f"{rec.path}: metadata sawtooth_twin.radius = "
                                 f"{meta.get('radius')!r}; allowed: a number [m]") from None
        topics = {key: TOPICS[key].under(ns) for key in ("cloud", "markers", "drift")}
        cloud = markers = None
        drift, t_frame = math.nan, math.nan
        for _, channel, message, msg in rec.messages(list(topics.values())):
            t = message.log_time * 1e-9
            if at is not None and t > at + 1e-9:
                break
            if channel.topic == topics["markers"]:
                markers = msg
            elif channel.topic == topics["drift"]:
                drift = float(msg.data)
            else:
                cloud, t_frame = msg, t
        note = rec.damage_note()
    if cloud is None:
        when = f" at or before t = {at:g} s" if at is not None else ""
        raise RecordingError(f"{mcap_path}: no {topics['cloud']} message{when}: nothing to draw")
    try:
        arrays = ma.cloud_arrays(cloud)
        lines = ma.marker_polylines(markers) if markers is not None else {}
    except ValueError as exc:  # a message of the right type that does not decode
        raise RecordingError(f"{mcap_path}: the frame at t = {t_frame:g} s: {exc}") from None
    _draw(png, arrays, lines, radius=radius, dpi=dpi,
          title=_title(t_frame, len(arrays["x"]), int(arrays["tracer"].sum()), drift))
    return Picture(png=png, time=t_frame, spheres=len(arrays["x"]),
                   tracers=int(arrays["tracer"].sum()), drift=drift, note=note)


def _title(t: float, spheres: int, tracers: int, drift: float) -> str:
    speed = f", drift {drift * 1e3:.1f} mm/s" if math.isfinite(drift) else ""
    return (f"t = {t:.2f} s of simulated time: {spheres} spheres ({tracers} tracers in orange)"
            f"{speed}")


def _draw(png: Path, arrays: dict, lines: dict, *, radius: float, dpi: int, title: str) -> None:
    """The channel along the horizontal axis (y), across it x, in mm."""
    # matplotlib is heavy and only this command draws
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # after the backend is chosen
    from matplotlib.collections import PatchCollection  # (matplotlib, as above)
    from matplotlib.patches import Circle  # (matplotlib, as above)

    walls = lines.get("walls", [])
    ys = [p[:, 1] for p in walls] or [arrays["y"]]
    xs = [p[:, 0] for p in walls] or [arrays["x"]]
    y_lo, y_hi = min(a.min() for a in ys) * 1e3, max(a.max() for a in ys) * 1e3
    x_lo, x_hi = min(a.min() for a in xs) * 1e3, max(a.max() for a in xs) * 1e3
    width = 14.0
    fig, ax = plt.subplots(figsize=(width, max(1.5, width * (x_hi - x_lo) / (y_hi - y_lo)) + 0.8))
    for p in lines.get("cells", []):
        ax.plot(p[:, 1] * 1e3, p[:, 0] * 1e3, color=CELL_COLOUR, lw=0.6, zorder=1)
    for p in walls:
        ax.plot(p[:, 1] * 1e3, p[:, 0] * 1e3, color=WALL_COLOUR, lw=1.2, zorder=3)
    tracer = arrays["tracer"].astype(bool)
    discs = [Circle((y * 1e3, x * 1e3), radius * 1e3) for x, y in zip(arrays["x"], arrays["y"])]
    ax.add_collection(PatchCollection(
        discs, facecolor=[TRACER_COLOUR if t else SPHERE_COLOUR for t in tracer],
        edgecolor="0.25", linewidth=0.4, zorder=2))
    ax.set_xlim(y_lo - 2, y_hi + 2)
    ax.set_ylim(x_lo - 2, x_hi + 2)
    ax.set_aspect("equal")
    ax.set_xlabel("y [mm] (along the channel; the spheres drift towards -y)")
    ax.set_ylabel("x [mm]")
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=dpi)
    plt.close(fig)
