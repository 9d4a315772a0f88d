# SPDX-License-Identifier: MIT
"""How hard the twin's inputs press on it: shaker commands received, and dropped before the twin
could take them, per wall second.

A command subscription keeps the last 10 messages (``interface.COMMAND``); commands that arrive
faster than the node takes them push older ones out of that queue unseen (the middleware
reports no event for it). DDS numbers each publisher's messages (the
``publication_sequence_number`` of rclpy's MessageInfo), so a gap in one publisher's numbers is
the count of its messages dropped. Jazzy's MessageInfo does not say which publisher sent a
message, so each number continues the publisher whose last number is the highest below it
(a new publisher when none is below): exact for one publisher per topic, and for several as
long as none drops; with several dropping at once, the total is shared out among them by that
rule. No rclpy here: the node passes the numbers in, a test passes its own.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

PERIOD = 1.0  # [s wall] over which the rates are counted
PUBLISHERS = 16  # per topic followed at most (the longest unheard of is forgotten)


@dataclass(frozen=True)
class Rates:
    """One period's counts: commands received and dropped per wall second, and the topics that
    dropped some (sorted keys)."""
    received_per_s: float = 0.0
    dropped_per_s: float = 0.0
    dropping: tuple[str, ...] = ()


class InputPressure:
    """Counts commands (:meth:`received`) and the gaps in their publishers' sequence numbers;
    :meth:`rates` gives the last whole period's rates. ``clock``: wall seconds (monotonic)."""

    def __init__(self, clock: Callable[[], float] = time.monotonic) -> None:
        self._clock = clock
        self._last: dict[str, list[int]] = {}  # topic -> each publisher's last number
        self.received_total = 0
        self.dropped_total = 0
        self._start = clock()
        self._received = 0
        self._dropped: dict[str, int] = {}
        self._rates = Rates()

    def received(self, topic: str, sequence: int | None) -> None:
        """A command taken on ``topic`` with its publication ``sequence`` number (None: the
        middleware gives none)."""
        self._roll()
        self.received_total += 1
        self._received += 1
        if sequence is None:
            return
        lasts = self._last.setdefault(topic, [])
        below = [k for k, last in enumerate(lasts) if last < sequence]
        if not below:                       # a publisher not heard from before
            lasts.append(sequence)
            del lasts[:-PUBLISHERS]
            return
        k = max(below, key=lambda k: lasts[k])
        gap = sequence - lasts[k] - 1
        del lasts[k]
        lasts.append(sequence)              # kept in the order last heard from
        if gap > 0:
            self.dropped_total += gap
            self._dropped[topic] = self._dropped.get(topic, 0) + gap

    def rates(self) -> Rates:
        """The rates of the last whole period (zeros before the first one ends)."""
        self._roll()
        return self._rates

    def _roll(self) -> None:
        now = self._clock()
        elapsed = now - self._start
        if elapsed < PERIOD:
            return
        if elapsed >= 2 * PERIOD:   # a quiet stretch: the last period held nothing
            self._received, self._dropped = 0, {}
            elapsed = PERIOD
        self._rates = Rates(self._received / elapsed, sum(self._dropped.values()) / elapsed,
                            tuple(sorted(t for t, n in self._dropped.items() if n)))
        self._start, self._received, self._dropped = now, 0, {}
