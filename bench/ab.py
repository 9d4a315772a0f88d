# SPDX-License-Identifier: MIT
"""Two simulators of one scene timed side by side: the same steps in turn (so at the same drive
phase, as the cost of a step follows the phase), which goes first alternating, on wall and on
CPU time (the machine is shared and noisy: compare ratios measured in one run, take medians)."""
from __future__ import annotations

import json
import statistics
import sys
import time
from pathlib import Path

from sawtooth_twin import Simulator

OUT = Path(__file__).resolve().parent.parent / "docs" / "benchmarks"


def alternate(sims: dict[str, Simulator], steps: int, repeats: int) -> dict[str, dict]:
    """ns per particle-step of each of the two ``sims`` (name -> Simulator) over ``repeats``
    alternating runs of ``steps`` steps, after a warm run of a tenth of that: name ->
    {"median", "runs", "cpu_runs"} (wall and process CPU time of each run)."""
    n = len(next(iter(sims.values())).tracers)
    out = {name: {"runs": [], "cpu_runs": []} for name in sims}
    for sim in sims.values():
        sim.run_steps(max(1, steps // 10))  # first rebuilds and re-sorts, caches warm
    names = list(sims)
    for r in range(repeats):
        for name in (names if r % 2 == 0 else names[::-1]):
            t0, c0 = time.perf_counter(), time.process_time()
            sims[name].run_steps(steps)
            out[name]["runs"].append((time.perf_counter() - t0) / (steps * n) * 1e9)
            out[name]["cpu_runs"].append((time.process_time() - c0) / (steps * n) * 1e9)
    for o in out.values():
        o["median"] = statistics.median(o["runs"])
    return out


def ratio(a: dict, b: dict, key: str = "runs") -> float:
    """Median over the repeats of b's time / a's time (above 1: a is faster)."""
    return statistics.median(y / x for x, y in zip(a[key], b[key]))


def command_line() -> str:
    """The command that is running, as the report quotes it (``.venv/bin/python bench/...``)."""
    script = Path(sys.argv[0]).resolve().relative_to(OUT.parent.parent)
    return " ".join([".venv/bin/python", str(script), *sys.argv[1:]])


def save_report(stem: str, lines: list[str], *, cpu: str, command: str, rows: list) -> None:
    """Write the table ``lines`` to docs/benchmarks/<stem>.md and the rows, with the CPU and
    the command, to <stem>.json."""
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / f"{stem}.md").write_text("\n".join(lines) + "\n")
    (OUT / f"{stem}.json").write_text(json.dumps({"cpu": cpu, "command": command,
                                                  "rows": rows}, indent=1))
    print(f"wrote {OUT}/{stem}.md, .json")
