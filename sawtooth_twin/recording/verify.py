# SPDX-License-Identifier: MIT
"""Replay a twin recording offline through the engine and compare the poses.

The recording holds the scene (metadata ``sawtooth_twin``), the initial drive and every command
the node received, each at the simulated time it was applied. Driving a fresh :class:`Twin` with
the same commands at the same steps must give the recorded positions bit for bit: the engine is
deterministic, and the node adds nothing of its own.

The file is read by the shared reader (``reader.py``): a recording cut short (e.g. by SIGKILL)
is compared as far as its complete chunks go, with a warning on stderr. A damaged part is
skipped (the reader warns); a frame lost in it is simply not compared, but a command may have
been lost in it too, after which no frame can be re-run: the comparison then stops at the
damaged part's first possible time (where the summary's chunk index shows it held no command,
it goes on). Every message compared passed its checks, so a difference is the engine's, never
the file's.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..engine.scene import Scene
from ..ros.commands import CommandRejected
from ..ros.interface import DRIVE_TOPICS, TOPICS
from ..ros.twin import Twin, with_drive
from .reader import Damage, Recording, RecordingError

POSES = TOPICS["poses"].type_name
# the command a recorded drive topic carries, by the end of its name (any namespace)
COMMANDS = {"/" + TOPICS[name].name: name for name in DRIVE_TOPICS}


@dataclass(frozen=True)
class Comparison:
    """frames compared; commands replayed (rejected: refused again, as by the node); the largest
    position difference [m] over all frames (0.0 when the twin is reproduced exactly);
    recovered: the file had no summary (cut short) and was read record by record; stopped_at
    [s]: simulated time at which a damaged part that may have held a command ended the
    comparison (None: compared to the end); note: the reader's count of damaged parts skipped
    ('' or '; N damaged parts skipped ...')."""
    frames: int
    commands: int
    rejected: int
    max_difference: float
    recovered: bool = False
    stopped_at: float | None = None
    note: str = ""


def reproduce(path: str | Path) -> Comparison:
    """Drive the engine with the recorded commands and compare every recorded PoseArray.
    RecordingError (one line) when the file cannot be read or holds no twin recording."""
    with Recording(path) as rec:
        poses = [t for t, schema in rec.index.topics().items() if schema == POSES]
        if rec.index.counts is not None and rec.index.message_count(poses) == 0:
            what = (f"was cut short (no summary) after {rec.index.records} complete records, "
                    "before any complete PoseArray frame" if rec.cut_short
                    else "holds no PoseArray frame"
                    + (" outside its damaged parts" if rec.damage else ""))
            raise RecordingError(f"{rec.path} {what}: nothing to compare")
        meta = rec.metadata()
        try:
            text = meta["scene_yaml"]
            amplitude, frequency = float(meta["amplitude"]), float(meta["frequency"])
            rate = float(meta["publish_rate"])
        except (KeyError, ValueError) as exc:
            raise RecordingError(f"{rec.path}: the sawtooth_twin metadata lacks or garbles "
                                 f"{exc}: not a recording of this twin node") from None
        scene = with_drive(Scene.from_yaml_text(text, source=f"{rec.path} metadata"),
                           amplitude, frequency)
        twin = Twin(scene, publish_rate=rate, drift_window=1.0)
        commands_of = {t: name for t, schema in rec.index.topics().items()
                       for suffix, name in COMMANDS.items()
                       if t.endswith(suffix) and schema == TOPICS[name].type_name}
        topics = poses + list(commands_of)
        warning = rec.cut_warning(topics, doing="comparing")
        if warning:
            print(warning, file=sys.stderr, flush=True)
        command_ids = {cid for cid, c in rec.index.channels.items() if c.topic in commands_of}
        frames = commands = rejected = 0
        worst = 0.0
        last = -1
        stop = None
        for schema, channel, message, msg in rec.messages(topics):
            stop = _stop_time(rec.damage, command_ids)
            if stop is not None and message.log_time >= stop:
                break
            if message.log_time < last:   # file order (a cut file) is the node's time order
                raise RecordingError(f"{rec.path}: {channel.topic} at {message.log_time} ns "
                                     f"comes after a message at {last} ns; cannot re-run it")
            last = message.log_time
            # a message logged at t belongs to step t / dt (a command applies from there on);
            # frame by frame, as the node runs (and as it keeps the engine's logs bounded)
            target = message.log_time // twin.dt_ns
            while twin.sim.step_count < target:
                twin.run_towards(target)
            if channel.topic in commands_of:
                commands += 1
                try:
                    twin.command(commands_of[channel.topic], msg.data)
                except CommandRejected:
                    rejected += 1
            else:
                recorded = np.array([[p.position.x, p.position.y] for p in msg.poses])
                if recorded.shape != twin.sim.positions.shape:
                    raise RecordingError(f"{rec.path}: the frame at t = "
                                         f"{message.log_time * 1e-9:.6g} s has {len(recorded)}"
                                         f" poses, the recorded scene "
                                         f"{len(twin.sim.positions)} spheres")
                worst = max(worst, float(np.max(np.abs(recorded - twin.sim.positions))))
                frames += 1
        stop = _stop_time(rec.damage, command_ids)
        if frames == 0 and rec.damage:
            raise RecordingError(f"{rec.path}: no frame before its first damaged part"
                                 f"{'' if stop is None else f' (t = {stop * 1e-9:.6g} s)'}: "
                                 "nothing to compare")
    return Comparison(frames=frames, commands=commands, rejected=rejected, max_difference=worst,
                      recovered=rec.recovered, stopped_at=None if stop is None else stop * 1e-9,
                      note=rec.damage_note())


def _stop_time(damage: list[Damage], command_ids: set[int]) -> int | None:
    """[ns] The earliest time a damaged part may have lost a command at (None: none may)."""
    times = [d.t_lo or 0 for d in damage
             if d.channels is None or d.channels & command_ids]
    return min(times) if times else None
