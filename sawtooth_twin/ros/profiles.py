# SPDX-License-Identifier: MIT
"""Drive-command profiles for the shaker commander: YAML -> a time-ordered list of commands.

A profile file (see ``config/commands/``) holds one of::

    type: constant                     # both values at t = 0
    amplitude: 0.0075                  # [m]
    frequency: 5.0                     # [Hz]

    type: step                         # each step holds from its time on
    steps:
      - {time: 0.0, amplitude: 0.0075, frequency: 5.0}
      - {time: 4.0, amplitude: 0.0}    # a step may set one value only

    type: sweep                        # one value in equal steps, the other held
    parameter: amplitude               # or frequency
    start: 0.002                       # first value
    stop: 0.015                        # last value
    steps: 14                          # values from start to stop, both included
    begin: 0.0                         # time of the first value [s]
    duration: 13.0                     # time from the first to the last value [s]
    frequency: 6.4                     # the held value (here: of the other parameter)

Times are seconds on the commander's clock (simulated time when it runs with use_sim_time,
as the twin publishes /clock). Values are checked against the twin's command ranges here, so a
profile cannot ask for what the twin would refuse as out of range.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from ..engine.bounds import check_keys
from ..errors import SceneError
from ..resources import load_yaml
from .commands import COMMAND_RANGES, CommandRejected, checked_value


class ProfileError(SceneError):
    """A profile file that cannot be used; the message names the key and what is allowed."""


@dataclass(frozen=True, order=True)
class Command:
    """Publish ``value`` on ``shaker/<name>`` at ``time`` [s]."""
    time: float
    name: str
    value: float


def _keys(block: object, where: str, required: tuple[str, ...], optional: tuple[str, ...] = ()
          ) -> dict:
    return check_keys(block, where, required + optional, required=required, error=ProfileError)


def _value(block: dict, key: str, where: str) -> float:
    try:
        return checked_value(f"{where}.{key}", block[key], *COMMAND_RANGES[key])
    except CommandRejected as exc:
        raise ProfileError(str(exc)) from None


def _time(block: dict, key: str, where: str, *, positive: bool = False) -> float:
    v = block[key]
    ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and \
        (v > 0 if positive else v >= 0)
    if not ok:
        raise ProfileError(f"{where}.{key} = {v!r}; allowed: a number of seconds "
                           f"{'> 0' if positive else '>= 0'}")
    return float(v)


def parse_profile(data: object, *, source: str = "profile") -> list[Command]:
    """The commands of a profile mapping (the module docstring gives the schema), in time
    order."""
    kinds = ("constant", "step", "sweep")
    if not isinstance(data, dict) or data.get("type") not in kinds:
        got = data.get("type") if isinstance(data, dict) else data
        raise ProfileError(f"{source}: type = {got!r}; allowed: {', '.join(kinds)}")
    kind = data["type"]
    if kind == "constant":
        d = _keys(data, source, ("type", "amplitude", "frequency"))
        return [Command(0.0, k, _value(d, k, source)) for k in ("amplitude", "frequency")]
    if kind == "step":
        d = _keys(data, source, ("type", "steps"))
        if not isinstance(d["steps"], list) or not d["steps"]:
            raise ProfileError(f"{source}.steps must be a non-empty list of "
                               f"{{time, amplitude and/or frequency}}")
        out = []
        for i, step in enumerate(d["steps"]):
            where = f"{source}.steps[{i}]"
            s = _keys(step, where, ("time",), ("amplitude", "frequency"))
            if len(s) == 1:
                raise ProfileError(f"{where} sets neither amplitude nor frequency")
            t = _time(s, "time", where)
            out += [Command(t, k, _value(s, k, where)) for k in ("amplitude", "frequency")
                    if k in s]
        return sorted(out)
    d = _keys(data, source, ("type", "parameter", "start", "stop", "steps", "duration"),
              ("begin", "amplitude", "frequency"))
    name = d["parameter"]
    if name not in COMMAND_RANGES:
        raise ProfileError(f"{source}.parameter = {name!r}; allowed: "
                           f"{', '.join(COMMAND_RANGES)}")
    held = "frequency" if name == "amplitude" else "amplitude"
    if held not in d:
        raise ProfileError(f"{source}: a sweep of {name} needs the held {held}")
    if name in d:
        raise ProfileError(f"{source}: {name} is swept (start/stop), so it cannot also be held")
    n = d["steps"]
    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        raise ProfileError(f"{source}.steps = {n!r}; allowed: an integer >= 2")
    lo = _value({name: d["start"]}, name, f"{source}.start")
    hi = _value({name: d["stop"]}, name, f"{source}.stop")
    begin = _time(d, "begin", source) if "begin" in d else 0.0
    span = _time(d, "duration", source, positive=True)
    out = [Command(begin, held, _value(d, held, source))]
    out += [Command(begin + span * k / (n - 1), name, lo + (hi - lo) * k / (n - 1))
            for k in range(n)]
    return sorted(out)


def load_profile(path: str | Path) -> list[Command]:
    """The commands of a profile file."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ProfileError(f"cannot read profile {path}: {exc.strerror}") from exc
    return parse_profile(load_yaml(text, source=str(path)), source=path.name)
