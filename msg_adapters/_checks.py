# SPDX-License-Identifier: MIT
"""Input checks shared by the adapters: every bad input names the argument and what is allowed."""
from __future__ import annotations

import math
import operator

import numpy as np


def points(name: str, value, *, n: int | None = None,
           columns: tuple[int, ...] = (2,)) -> np.ndarray:
    """``value`` as a finite float64 array of shape (n, c) with c in ``columns``.

    ``n`` (when given) is the row count the other arguments fixed.
    """
    arr = np.asarray(value, dtype=np.float64)
    if n == 0 and arr.size == 0:
        return np.zeros((0, columns[0]))
    if arr.ndim != 2 or arr.shape[1] not in columns:
        allowed = " or ".join(f"(n, {c})" for c in columns)
        raise ValueError(f"{name} must have shape {allowed}, got {arr.shape}")
    if n is not None and arr.shape[0] != n:
        raise ValueError(f"{name} has {arr.shape[0]} rows; the positions have {n}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (row {int(np.argwhere(~np.isfinite(arr))[0, 0])} "
                         "is not)")
    return arr


def finite(name: str, value) -> float:
    """``value`` as a finite Python float."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {x}")
    return x


def positive(name: str, value) -> float:
    """``value`` as a finite float > 0."""
    x = finite(name, value)
    if x <= 0.0:
        raise ValueError(f"{name} must be > 0, got {x}")
    return x


def integer(name: str, value) -> int:
    """``value`` as a Python int; floats are refused (stamps must be exact)."""
    if isinstance(value, bool):
        raise TypeError(f"{name} must be an integer (nanoseconds), got {value!r}")
    try:
        return operator.index(value)
    except TypeError:
        raise TypeError(f"{name} must be an integer (nanoseconds), got {value!r}") from None


def frame(value) -> str:
    """A non-empty frame id."""
    if not isinstance(value, str) or not value:
        raise ValueError(f"frame_id must be a non-empty string, got {value!r}")
    return value
