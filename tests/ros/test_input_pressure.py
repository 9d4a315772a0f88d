# SPDX-License-Identifier: MIT
"""The input-pressure counter without ROS: commands received and dropped (gaps in publication
sequence numbers) per wall second, on a clock the test moves."""
from __future__ import annotations

import pytest

from sawtooth_twin.ros.input_pressure import PERIOD, InputPressure


class Clock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


def test_one_publisher_gaps_are_the_drops_counted_per_second():
    clock = Clock()
    p = InputPressure(clock)
    for seq in [1, 2, 3, 10, 11, 50]:         # 6 dropped, then 38
        p.received("amplitude", seq)
        clock.t += 0.1
    assert p.rates().received_per_s == 0.0    # no whole period yet
    assert (p.received_total, p.dropped_total) == (6, 44)
    clock.t = 100.0 + PERIOD
    r = p.rates()
    assert r.received_per_s == pytest.approx(6 / PERIOD)
    assert r.dropped_per_s == pytest.approx(44 / PERIOD) and r.dropping == ("amplitude",)
    p.received("amplitude", 51)               # none dropped in the next period
    clock.t += PERIOD
    r = p.rates()
    assert r.received_per_s == pytest.approx(1 / PERIOD) and r.dropped_per_s == 0.0
    assert r.dropping == ()
    clock.t += 5 * PERIOD                     # quiet: the last period held nothing
    assert p.rates().received_per_s == 0.0


def test_two_publishers_interleaved_drop_nothing_and_their_gaps_are_their_own():
    p = InputPressure(Clock())
    for a, b in zip(range(1, 200), range(1, 200)):      # the same numbers, interleaved
        p.received("frequency", a)
        p.received("frequency", b)
    assert p.dropped_total == 0
    p.received("frequency", 1)                # a third publisher starts: no drop
    p.received("frequency", 205)              # one of the first two: 5 lost
    p.received("frequency", 2)                # the third goes on
    p.received("frequency", 200)              # the other of the first two goes on
    assert (p.received_total, p.dropped_total) == (402, 5)


def test_topics_apart_and_numbers_unknown():
    p = InputPressure(Clock())
    p.received("amplitude", 1)
    p.received("frequency", 7)                # another topic: another publisher
    p.received("amplitude", None)             # the middleware gives no number
    p.received("amplitude", 2)
    assert (p.received_total, p.dropped_total) == (4, 0)
