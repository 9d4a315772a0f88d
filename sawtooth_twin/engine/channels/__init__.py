# SPDX-License-Identifier: MIT
"""The channel shapes, one table: ``channel.shape`` -> its dataclass.

A shape is one module: a frozen dataclass (subclass of :class:`.base.Channel`) holding its
lengths, with its scene keys and their bounds, its right-wall polyline and profile, its
checks, and how one cell is packed. Adding a shape is one entry here plus that module; the
walls, lookup bins, clearance and faces built from the polyline are shared (``geometry.py``).
"""
from .base import Channel
from .sawtooth import SawtoothChannel
from .straight import StraightChannel

SHAPES: dict[str, type[Channel]] = {
    SawtoothChannel.shape: SawtoothChannel,
    StraightChannel.shape: StraightChannel,
}

__all__ = ["SHAPES", "Channel", "SawtoothChannel", "StraightChannel"]
