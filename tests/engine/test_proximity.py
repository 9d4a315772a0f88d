# SPDX-License-Identifier: MIT
"""The k-d tree closest pair equals brute force, open and periodic."""
import numpy as np
import pytest

from sawtooth_twin.engine.proximity import closest_pair


def brute(points, cutoff, period):
    best = None
    for i in range(len(points)):
        for j in range(i + 1, len(points)):
            d = points[i] - points[j]
            if period:
                d[1] -= period * round(d[1] / period)
            r = float(np.hypot(*d))
            if r < cutoff and (best is None or r < best[2]):
                best = (i, j, r)
    return best


@pytest.mark.parametrize("period", [None, 0.2, 0.05])
def test_closest_pair_equals_brute_force(rng, period):
    for n in (0, 1, 2, 40, 300):
        pts = np.c_[rng.uniform(-0.05, 0.05, n), rng.uniform(0, period or 0.2, n)]
        got, want = closest_pair(pts, 0.012, period), brute(pts, 0.012, period)
        assert (got is None) == (want is None)
        if got is not None:
            assert got[:2] == want[:2] and got[2] == pytest.approx(want[2], rel=1e-12)


def test_a_period_shorter_than_two_cutoffs_is_refused():
    with pytest.raises(ValueError, match="twice the cutoff"):
        closest_pair(np.zeros((3, 2)), 0.012, 0.02)
