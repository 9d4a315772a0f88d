"""Replay a twin recording offline through the engine and compare the poses.

The recording holds the scene (metadata ``sawtooth_twin``), the initial drive and every command
the node received, each at the simulated time it was applied. Driving a fresh :class:`Twin` with
the same commands at the same steps must give the recorded positions bit for bit: the engine is
deterministic, and the node adds nothing of its own.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from .errors import SceneError
from .scene import Scene
from .twin import CommandRejected, Twin, with_drive


@dataclass(frozen=True)
class Comparison:
    """frames compared; commands replayed (rejected: refused again, as by the node); the largest
    position difference [m] over all frames (0.0 when the twin is reproduced exactly)."""
    frames: int
    commands: int
    rejected: int
    max_difference: float


def _metadata(reader) -> dict[str, str]:
    for record in reader.iter_metadata():
        if record.name == "sawtooth_twin":
            return dict(record.metadata)
    raise SceneError("the recording has no 'sawtooth_twin' metadata record: not made by the "
                     "twin node")


def reproduce(path: str | Path) -> Comparison:
    """Drive the engine with the recorded commands and compare every recorded PoseArray."""
    with open(path, "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        meta = _metadata(reader)
        scene = with_drive(Scene.from_yaml_text(meta["scene_yaml"], source=f"{path} metadata"),
                           float(meta["amplitude"]), float(meta["frequency"]))
        twin = Twin(scene, publish_rate=float(meta["publish_rate"]), drift_window=1.0)
        frames = commands = rejected = 0
        worst = 0.0
        for schema, channel, message, msg in reader.iter_decoded_messages(log_time_order=True):
            name = channel.topic.rsplit("/", 1)[-1]
            if schema.name == "std_msgs/msg/Float64" and \
                    channel.topic.endswith(("/shaker/amplitude", "/shaker/frequency")):
                # a command logged at t was applied from step t / dt on
                twin.sim.run_steps(message.log_time // twin.dt_ns - twin.sim.step_count)
                commands += 1
                try:
                    twin.command(name, msg.data)
                except CommandRejected:
                    rejected += 1
            elif schema.name == "geometry_msgs/msg/PoseArray":
                twin.sim.run_steps(message.log_time // twin.dt_ns - twin.sim.step_count)
                recorded = np.array([[p.position.x, p.position.y] for p in msg.poses])
                worst = max(worst, float(np.max(np.abs(recorded - twin.sim.positions))))
                frames += 1
    return Comparison(frames=frames, commands=commands, rejected=rejected, max_difference=worst)
