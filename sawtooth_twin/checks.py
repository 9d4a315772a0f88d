# SPDX-License-Identifier: MIT
"""The checks of input numbers that every layer shares (scene keys, commands, parameters, sweep
specs): what counts as a number, and a finite number inside a range. Each refusal names the
input and the allowed range; the caller chooses the exception (all are SceneError's)."""
from __future__ import annotations

import math
import numbers

from .errors import SceneError


def is_real(value: object) -> bool:
    """True for an int or float (numpy's included), False for a bool or anything else."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def number_in(name: str, value: object, lo: float, hi: float, *,
              error: type[SceneError] = SceneError) -> float:
    """``value`` as a float if it is a finite number in [lo, hi]; else ``error`` naming
    ``name`` and the allowed range."""
    if not is_real(value):
        raise error(f"{name} = {value!r} is not a number; allowed: [{lo:g}, {hi:g}]")
    v = float(value)
    if not math.isfinite(v) or not lo <= v <= hi:
        raise error(f"{name} = {v!r} is outside the allowed range [{lo:g}, {hi:g}]")
    return v


def positive_number(name: str, value: object, *, zero: bool = False,
                    error: type[SceneError] = SceneError, unit: str = "") -> float:
    """``value`` as a float if it is a finite number > 0 (>= 0 with ``zero``); else ``error``
    naming ``name``."""
    ok = is_real(value) and math.isfinite(float(value)) and (
        float(value) >= 0 if zero else float(value) > 0)
    if not ok:
        raise error(f"{name} = {value!r}; allowed: a finite number{unit} "
                    f"{'>= 0' if zero else '> 0'}")
    return float(value)
