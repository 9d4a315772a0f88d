# SPDX-License-Identifier: MIT
"""The rerun sink: decoded frames of the twin in, a rerun recording out (an .rrd file, a viewer
it spawns, or one it connects to). It knows nothing of MCAP or ROS messages: ``feed.py`` turns
the twin's messages into its calls, for the replay (``recording/replay.py``, from an MCAP) and
for the live stream (``live.py``, from the running node).

Rerun layout, timeline ``sim_time`` (a duration): ``channel/walls``, ``channel/cells`` (static
LineStrips2D), ``spheres`` (Points2D, radii = sphere radius, tracers in another colour),
``spheres/velocity`` (Arrows2D, optional), ``plots/drift_speed``, ``plots/amplitude``,
``plots/frequency`` (Scalars), ``scene`` (static TextDocument of the scene YAML) and
``diagnostics`` (TextLog). Units stay SI: metres and seconds.
"""
from __future__ import annotations

import os
import shutil
import sys
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

# rerun reads this when it is imported: no telemetry unless the user asked for it.
os.environ.setdefault("RERUN_TELEMETRY_ENABLED", "false")

import numpy as np  # noqa: E402
import rerun as rr  # noqa: E402
import rerun.blueprint as rrb  # noqa: E402

from .url import checked_url  # noqa: E402

APP_ID = "sawtooth_twin"
TIMELINE = "sim_time"
# the entity of each series, by the interface's topic key (ros/interface.py TOPICS)
SERIES = {"drift": "plots/drift_speed", "amplitude": "plots/amplitude",
          "frequency": "plots/frequency"}
LINE_GROUPS = ("walls", "cells")  # marker namespaces drawn, as channel/<ns>

ARROW_SECONDS = 0.05
"""Velocity arrows show the displacement over this time [s] (v = 0.2 m/s -> 10 mm arrow)."""
SPHERE_RGB = (150, 155, 165)     # steel
TRACER_RGB = (230, 85, 13)       # orange
ARROW_RGB = (60, 120, 220)
FLUSH_FRAMES = 256               # frames buffered before one columnar send (bounds memory)
# diagnostic levels (msg_adapters.Status.level) -> rerun's TextLog levels
TEXT_LOG_LEVELS = {"OK": "INFO", "WARN": "WARN", "ERROR": "ERROR", "STALE": "DEBUG"}


class ViewerError(RuntimeError):
    """The rerun viewer could not be opened, or did not receive the data."""


def blueprint(series: Iterable[str]) -> rrb.Blueprint:
    """The channel and spheres in one 2-D view, each series (entity paths) in its own plot."""
    return rrb.Blueprint(rrb.Horizontal(
        rrb.Spatial2DView(origin="/", contents=["/channel/**", "/spheres/**"], name="channel"),
        rrb.Vertical(*(rrb.TimeSeriesView(origin=e, name=e.split("/")[-1]) for e in series)),
        column_shares=[3, 1]), collapse_panels=False)


def viewer_executable() -> str | None:
    """The ``rerun`` viewer on PATH, else the one installed beside this Python (a venv that
    was not activated); None lets rerun search and report."""
    found = shutil.which("rerun")
    if found:
        return found
    sibling = Path(sys.executable).with_name("rerun")
    return str(sibling) if sibling.is_file() else None


def open_stream(name: str, *, rrd: Path | None = None, spawn: bool = False,
                url: str | None = None, layout: rrb.Blueprint) -> rr.RecordingStream:
    """A recording stream named ``name`` writing to the ``rrd`` file, a spawned viewer, or
    both (ViewerError when the viewer cannot start); or streaming to the viewer (or server)
    at ``url`` (see :func:`checked_url`; it returns at once, reachable or not)."""
    rec = rr.RecordingStream(APP_ID)
    # Only the simulated time is meaningful; the wall clock of the logging is not.
    rec.set_log_time_enabled(False)
    rec.set_log_tick_enabled(False)
    if url is not None:
        rec.connect_grpc(checked_url(url), default_blueprint=layout)
    elif spawn:
        try:
            rr.spawn(connect=False, executable_path=viewer_executable(), recording=rec)
        except RuntimeError as exc:    # no viewer executable, or it would not start
            raise ViewerError(f"cannot open the rerun viewer: {exc}") from exc
        sinks: list[Any] = [rr.GrpcSink()]
        if rrd is not None:
            sinks.append(rr.FileSink(str(rrd)))
        rec.set_sinks(*sinks, default_blueprint=layout)
    else:
        assert rrd is not None
        rec.save(rrd, default_blueprint=layout)
    rec.send_recording_name(name)
    return rec


def _rgba(color: Sequence[float]) -> tuple[int, int, int, int] | None:
    """(r, g, b, a) in [0, 1] -> RGBA bytes; None when unset (all zero)."""
    if not any(color):
        return None
    return tuple(int(round(255 * min(max(v, 0.0), 1.0))) for v in color)  # type: ignore[return-value]


class RerunSink:
    """Logs the twin's decoded frames to ``rec`` (see the module docstring for the layout).

    radius [m]: the spheres' radius; velocities: add velocity arrows (displacement over
    ARROW_SECONDS); flush_frames: sphere frames buffered before one columnar send. Times are
    integer nanoseconds of simulated time. ``logged`` holds the entity paths written so far.
    Call :meth:`close` at the end (it sends what is buffered and closes the stream).
    """

    def __init__(self, rec: rr.RecordingStream, *, radius: float, velocities: bool = False,
                 flush_frames: int = FLUSH_FRAMES) -> None:
        self.rec, self.radius, self.velocities = rec, radius, velocities
        self.flush_frames = flush_frames
        self.logged: set[str] = set()
        self._series: dict[str, tuple[list[int], list[float]]] = {}
        self._clear()

    def _clear(self) -> None:
        self._times: list[int] = []
        self._pos: list[np.ndarray] = []
        self._rgb: list[np.ndarray] = []
        self._vel: list[np.ndarray] = []

    def scene(self, yaml_text: str) -> None:
        """The scene's YAML as a static text document."""
        self.rec.log("scene", rr.TextDocument(f"```yaml\n{yaml_text.rstrip()}\n```",
                                              media_type="text/markdown"), static=True)
        self.logged.add("scene")

    def lines(self, markers: Iterable[Any]) -> None:
        """Static line strips of the marker lines in LINE_GROUPS (``msg_adapters.MarkerLines``:
        ns, polylines [m], rgba, width [m]); strips of fewer than 2 points are left out."""
        groups: dict[str, tuple[list[np.ndarray], list[Any], list[float]]] = {}
        for m in markers:
            if m.ns not in LINE_GROUPS:
                continue
            strips = [np.asarray(s)[:, :2] for s in m.polylines if len(s) >= 2]
            strips_, colors, radii = groups.setdefault(f"channel/{m.ns}", ([], [], []))
            strips_ += strips
            colors += [_rgba(m.rgba)] * len(strips)
            radii += [0.5 * m.width] * len(strips)   # the width is the line's diameter
        for entity, (strips, colors, radii) in groups.items():
            if not strips:
                continue
            self.rec.log(entity, rr.LineStrips2D(
                strips,
                colors=colors if all(c is not None for c in colors) else None,
                radii=radii if all(r > 0 for r in radii) else None), static=True)
            self.logged.add(entity)

    def spheres(self, t_ns: int, columns: Mapping[str, np.ndarray]) -> None:
        """One frame of spheres: arrays by field (x, y [m]; vx, vy [m/s] with velocities;
        optional id to order them, tracer to colour them). KeyError naming a missing field."""
        missing = [k for k in ("x", "y") + (("vx", "vy") if self.velocities else ())
                   if k not in columns]
        if missing:
            raise KeyError(f"at {t_ns * 1e-9:.6g} s the frame lacks the field(s) "
                           f"{', '.join(missing)}; it has {', '.join(columns)}")
        order = np.argsort(columns["id"], kind="stable") if "id" in columns else slice(None)
        xy = np.column_stack([columns["x"], columns["y"]]).astype(np.float32)[order]
        tracer = ((columns["tracer"] != 0)[order] if "tracer" in columns
                  else np.zeros(len(xy), bool))
        self._times.append(t_ns)
        self._pos.append(xy)
        self._rgb.append(np.where(tracer[:, None], TRACER_RGB, SPHERE_RGB).astype(np.uint8))
        if self.velocities:
            v = np.column_stack([columns["vx"], columns["vy"]]).astype(np.float32)[order]
            self._vel.append(v * ARROW_SECONDS)
        if len(self._times) >= self.flush_frames:
            self._send_spheres()

    def scalar(self, entity: str, t_ns: int, value: float) -> None:
        """One value of a series (sent as one column at :meth:`close`)."""
        ts, vs = self._series.setdefault(entity, ([], []))
        ts.append(t_ns)
        vs.append(float(value))

    def diagnostics(self, t_ns: int, statuses: Iterable[Any]) -> None:
        """Diagnostic statuses (``msg_adapters.Status``: name, level, message) as text log
        rows at ``t_ns``."""
        self.rec.set_time(TIMELINE, duration=np.timedelta64(t_ns, "ns"))
        for st in statuses:
            self.rec.log("diagnostics", rr.TextLog(f"{st.name}: {st.message}",
                                                   level=TEXT_LOG_LEVELS.get(st.level)))
            self.logged.add("diagnostics")

    def _send_spheres(self) -> None:
        if not self._times:
            return
        lengths = np.array([len(p) for p in self._pos])
        pos = np.concatenate(self._pos)
        time = rr.TimeColumn(TIMELINE, duration=np.array(self._times, dtype="timedelta64[ns]"))
        self.rec.send_columns("spheres", indexes=[time], columns=rr.Points2D.columns(
            positions=pos, radii=np.full(len(pos), self.radius, np.float32),
            colors=np.concatenate(self._rgb)).partition(lengths))
        self.logged.add("spheres")
        if self.velocities:
            self.rec.send_columns("spheres/velocity", indexes=[time], columns=rr.Arrows2D.columns(
                origins=pos, vectors=np.concatenate(self._vel),
                colors=np.tile(np.array(ARROW_RGB, np.uint8), (len(pos), 1))
            ).partition(lengths))
            self.logged.add("spheres/velocity")
        self._clear()

    def flush(self) -> None:
        """Send the buffered spheres and series."""
        self._send_spheres()
        for entity, (ts, vs) in self._series.items():
            if ts:
                self.rec.send_columns(entity, indexes=[rr.TimeColumn(
                    TIMELINE, duration=np.array(ts, dtype="timedelta64[ns]"))],
                    columns=rr.Scalars.columns(scalars=np.array(vs)))
                self.logged.add(entity)
        self._series.clear()

    def close(self, *, rrd: Path | None = None) -> None:
        """Flush every sink and close them (the .rrd gets its footer); ViewerError when the
        viewer did not receive the data (``rrd``, if given, is named as written)."""
        try:
            self.rec.flush()
        except RuntimeError as exc:   # the gRPC sink never reached the viewer
            done = f"; {rrd} was written" if rrd is not None else ""
            raise ViewerError(f"the rerun viewer did not receive the data ({exc}){done}") \
                from exc
        finally:
            self.rec.disconnect()
