# SPDX-License-Identifier: MIT
"""A failed run is a row, not a crash: how an exception becomes what a study records, the same
way in every study (the sweeps' ``status``, the stability report's ``outcome``)."""
from __future__ import annotations

import traceback
from dataclasses import dataclass
from pathlib import Path

from ..errors import SceneError, SimulationUnstable

KINDS = ("scene", "refused", "diverged", "bug")


@dataclass(frozen=True)
class Failure:
    """What ended a run early. kind: ``scene`` (the scene was refused), ``refused`` (the
    time-step check refused it before any step), ``diverged`` (a run-time guard stopped it),
    ``bug`` (any other exception); error: the exception's class name; message: one line (for
    a bug with the file and line it came from); time: simulated time of a divergence [s]."""

    kind: str
    error: str
    message: str
    time: float | None = None


def one_line(text: object) -> str:
    """``text`` with its whitespace (newlines included) collapsed to single spaces."""
    return " ".join(str(text).split())


def failure(exc: BaseException, *, started: bool) -> Failure:
    """The Failure of ``exc``, raised before (``started`` False) or during the run."""
    if isinstance(exc, SimulationUnstable):
        return Failure("diverged" if started else "refused", type(exc).__name__, one_line(exc),
                       exc.time if started else None)
    if isinstance(exc, SceneError):
        return Failure("scene", type(exc).__name__, one_line(exc))
    where = traceback.extract_tb(exc.__traceback__)[-1]
    return Failure("bug", type(exc).__name__, one_line(
        f"{type(exc).__name__}: {exc} ({Path(where.filename).name}:{where.lineno})"))
