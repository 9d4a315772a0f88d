# SPDX-License-Identifier: MIT
"""What a scene number may be, and the readers of scene blocks that check it.

Every key of a scene that holds a number has a :class:`Bound` (the table is ``scene.BOUNDS``; a
channel shape adds its own keys'), and every refusal quotes the range with its unit and why.
The readers here are the only place a scene's numbers are read, so every key is checked the
same way: finite, of the right type, inside the caller's range narrowed to the key's bound.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any, Mapping

from ..checks import is_real
from ..errors import SceneError


@dataclass(frozen=True)
class Bound:
    """The values a scene number may take: [lo, hi] ((lo, hi] with ``lo_open``) in ``unit``,
    and why: the message of a refusal quotes both."""

    lo: float
    hi: float
    unit: str
    why: str
    lo_open: bool = False


# The drive that a scene, a drive command and ``Simulator.set_drive`` may ask for: one table,
# which ``scene.BOUNDS`` holds as ``drive.*`` and ``ros/commands.py`` as COMMAND_RANGES. It
# lives here, not in scene.py, so that the shaker commander checks its profiles against it
# without loading the scene parser (and numpy).
DRIVE_BOUNDS: dict[str, Bound] = {
    "amplitude": Bound(0.0, 1.0, "m", "a metre of stroke: 50 x the fig6 sweep's largest, and "
                       "room for a test's 0.31 m at 1 Hz; within it the engine's own check, "
                       "can dt resolve the impacts, has the last word"),
    "frequency": Bound(0.0, 100.0, "Hz", "15 x the paper's 6.4 Hz"),
}


def num_text(x: float | None, missing: str) -> str:
    """1.0 as 1.0 (as the messages always had it), 1e12 as 1e+12, not 1000000000000.0."""
    if x is None:
        return missing
    return str(x) if x == 0 or not math.isfinite(x) or 1e-4 <= abs(x) < 1e6 else f"{x:.6g}"


def range_text(lo: float | None, hi: float | None, lo_open: bool, unit: str = "") -> str:
    """``[lo, hi] unit`` (``(lo, hi]`` when ``lo_open``), open ends as -inf and inf."""
    text = f"{'(' if lo_open else '['}{num_text(lo, '-inf')}, {num_text(hi, 'inf')}]"
    return f"{text} {unit}" if unit else text


def check_keys(block: Any, where: str, allowed: tuple[str, ...], *,
               required: tuple[str, ...] = (), error: type[SceneError] = SceneError
               ) -> Mapping[str, Any]:
    """``block`` if it is a mapping of allowed keys holding the ``required`` ones; ``error``
    (a SceneError) naming ``where`` otherwise."""
    if not isinstance(block, Mapping):
        raise error(f"{where}: expected a mapping with keys {', '.join(allowed)}, "
                    f"got {type(block).__name__}")
    unknown = [k for k in block if k not in allowed]
    if unknown:
        raise error(f"{where}: unknown key {unknown[0]!r}; allowed keys: {', '.join(allowed)}")
    missing = [k for k in required if k not in block]
    if missing:
        raise error(f"{where}: missing {', '.join(missing)}")
    return block


class Reader:
    """Reads the numbers of scene blocks against a table of bounds (dotted key -> Bound, with
    ``contacts.*.`` standing for every contact kind)."""

    def __init__(self, bounds: Mapping[str, Bound]) -> None:
        self.bounds = bounds

    def bound_of(self, name: str) -> Bound | None:
        """The Bound of a dotted scene key (contacts.particle.k_n -> contacts.*.k_n), if any."""
        return self.bounds.get(re.sub(r"^contacts\.[^.]+\.", "contacts.*.", name))

    def _narrowed(self, name: str, lo: float | None, hi: float | None, lo_open: bool
                  ) -> tuple[float | None, float | None, bool, str]:
        """The caller's range intersected with the key's bound: (lo, hi, lo_open, ' (why)')."""
        b = self.bound_of(name)
        if b is None:
            return lo, hi, lo_open, ""
        if lo is None or b.lo > lo:
            lo, lo_open = b.lo, b.lo_open
        elif b.lo == lo:
            lo_open = lo_open or b.lo_open
        hi = b.hi if hi is None else min(hi, b.hi)
        return lo, hi, lo_open, f" ({b.why})"

    def check(self, name: str, value: float) -> None:
        """SceneError unless ``value`` is inside the bound of ``name`` (used on dataclasses that
        did not come through the parser: Scene.with_changes)."""
        b = self.bound_of(name)
        if b is None:
            return
        ok = (value > b.lo if b.lo_open else value >= b.lo) and value <= b.hi
        if not ok:  # also NaN
            raise SceneError(f"{name} = {value!r} is outside the allowed range "
                             f"{range_text(b.lo, b.hi, b.lo_open, b.unit)} ({b.why})")

    def number(self, block: Mapping[str, Any], key: str, where: str, *, lo: float | None = None,
               hi: float | None = None, lo_open: bool = False, default: float | None = None,
               required: bool = True) -> float | None:
        """Read a finite float in [lo, hi] (or (lo, hi] with ``lo_open``), narrowed to the
        key's bound, naming the allowed range."""
        name = f"{where}.{key}"
        lo, hi, lo_open, why = self._narrowed(name, lo, hi, lo_open)
        b = self.bound_of(name)
        rng = range_text(lo, hi, lo_open, b.unit if b else "")
        if key not in block:
            if required and default is None:
                raise SceneError(f"{name} is missing; allowed range {rng}")
            return default
        value = block[key]
        if not is_real(value):
            raise SceneError(f"{name} must be a number in {rng}, got {value!r}")
        value = float(value)
        ok = math.isfinite(value)
        if ok and lo is not None:
            ok = value > lo if lo_open else value >= lo
        if ok and hi is not None:
            ok = value <= hi
        if not ok:
            raise SceneError(f"{name} = {value!r} is outside the allowed range {rng}{why}")
        return value

    def integer(self, block: Mapping[str, Any], key: str, where: str, *, lo: int,
                default: int | None = None) -> int | None:
        """Read an integer >= lo, at most the key's bound."""
        name = f"{where}.{key}"
        if key not in block:
            return default
        value = block[key]
        b = self.bound_of(name)
        allowed = f"in [{lo}, {b.hi}] ({b.why})" if b else f">= {lo}"
        if isinstance(value, bool) or not isinstance(value, int) or value < lo \
                or (b is not None and value > b.hi):
            raise SceneError(f"{name} must be an integer {allowed}, got {value!r}")
        return int(value)
