# SPDX-License-Identifier: MIT
"""Seeded fuzz of the scene loader: mutations of the standard scene, each built and run a few
steps, or refused. Run by ``tests/engine/test_scene_fuzz.py`` as a child process under a memory limit
(RLIMIT_AS), so that a regression that allocates without bound fails this process with a
MemoryError instead of taking the machine down.

Mutations: every key of config/scenes/standard.yaml (blocks and values) replaced by each of
VALUES or deleted, then ``--combos`` seeded draws of 2 or 3 value keys mutated at once. The
combined draws change values only (the blocks stay), so they need no kernel shape beyond the
single mutations': the standard scene's, and those without drive, base or sphere contacts
(numba's disk cache keeps them between runs).

One JSON line per mutation on stdout: {"changes": [[dotted key, repr(value)], ...], "keys":
[...], "outcome": "ran" | "refused" | "diverged" | "FAIL", "error": exception type, "message"}.
``ran``: built, STEPS steps, every position, velocity and spin finite. ``refused``: SceneError,
or SimulationUnstable from the up-front time-step check. ``diverged``: a guard caught the run
(the state is then restored: it must be finite). ``FAIL``: anything else (another exception, a
non-finite state, no answer within HANG_SECONDS). The last line is {"summary": counts}.

    python tests/engine/scene_fuzz.py --seed 11 --combos 200 [--memory-gb 3]
"""
from __future__ import annotations

import argparse
import copy
import json
import math
import random
import resource
import signal
import sys
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DELETE = "<delete>"
VALUES = (0, -1, math.nan, math.inf, -math.inf, "x", [1, 2], 1e30, 1e308, 10 ** 30, 2.5, None,
          True, {"a": 1}, DELETE)
STEPS = 20
# A guard against hangs only (issue 11: a wide cell's packing never finished): far above what
# any mutation needs, a kernel compile included.
HANG_SECONDS = 240


class Hang(Exception):
    pass


def key_paths(block: dict, prefix: tuple = ()) -> list[tuple]:
    """Every key path of a nested mapping, blocks before their keys."""
    out = []
    for key, value in block.items():
        out.append(prefix + (key,))
        if isinstance(value, dict):
            out.extend(key_paths(value, prefix + (key,)))
    return out


def mutated(base: dict, changes: list[tuple]) -> dict:
    scene = copy.deepcopy(base)
    for path, value in changes:
        node = scene
        for key in path[:-1]:
            node = node[key]
        if value == DELETE:
            del node[path[-1]]
        else:
            node[path[-1]] = copy.deepcopy(value)
    return scene


def mutations(base: dict, seed: int, combos: int) -> list[list[tuple]]:
    paths = key_paths(base)
    out = [[(path, value)] for path in paths for value in VALUES]
    leaves = [p for p in paths if not _is_block(base, p)]
    rng = random.Random(seed)
    for _ in range(combos):
        chosen = rng.sample(leaves, rng.choice((2, 3)))
        out.append([(path, rng.choice(VALUES)) for path in chosen])
    return out


def _is_block(base: dict, path: tuple) -> bool:
    node = base
    for key in path:
        node = node[key]
    return isinstance(node, dict)


def attempt(scene_dict: dict) -> tuple[str, str, str]:
    """(outcome, exception type or '', message) of one mutated scene."""
    import numpy as np

    from sawtooth_twin import Scene, SceneError, SimulationUnstable, Simulator

    try:
        sim = Simulator(Scene.from_dict(scene_dict))
    except (SceneError, SimulationUnstable) as exc:
        return "refused", type(exc).__name__, str(exc)
    outcome, error, message = "ran", "", ""
    try:
        sim.run_steps(STEPS)
    except SimulationUnstable as exc:
        outcome, error, message = "diverged", type(exc).__name__, str(exc)
    state = (sim.positions, sim.velocities, sim.spins)
    if not all(np.all(np.isfinite(a)) for a in state):
        return "FAIL", error, f"non-finite state after {outcome}: {message}"
    return outcome, error, message


def _on_alarm(signum, frame):
    raise Hang(f"no answer in {HANG_SECONDS} s")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--combos", type=int, default=200)
    ap.add_argument("--memory-gb", type=float, default=3.0,
                    help="address-space limit of this process (RLIMIT_AS)")
    args = ap.parse_args(argv)
    limit = int(args.memory_gb * (1 << 30))
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    sys.path.insert(0, str(ROOT))
    from sawtooth_twin.resources import load_yaml

    base = load_yaml((ROOT / "config" / "scenes" / "standard.yaml").read_text(),
                     source="standard")
    signal.signal(signal.SIGALRM, _on_alarm)
    counts: dict[str, int] = {}
    for changes in mutations(base, args.seed, args.combos):
        signal.alarm(HANG_SECONDS)
        try:
            outcome, error, message = attempt(mutated(base, changes))
        except BaseException as exc:  # noqa: BLE001 - every other outcome is a failure
            if isinstance(exc, KeyboardInterrupt):
                raise
            where = traceback.extract_tb(exc.__traceback__)[-1]
            outcome, error = "FAIL", type(exc).__name__
            message = f"{exc} ({Path(where.filename).name}:{where.lineno})"
        finally:
            signal.alarm(0)
        counts[outcome] = counts.get(outcome, 0) + 1
        print(json.dumps({"changes": [[".".join(p), repr(v)] for p, v in changes],
                          "keys": [list(p) for p, _ in changes], "outcome": outcome,
                          "error": error, "message": message[:2000]}), flush=True)
    print(json.dumps({"summary": counts}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
