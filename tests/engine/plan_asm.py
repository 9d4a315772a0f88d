"""The machine code sizes that ``tests/engine/test_plan.py`` compares: the step kernel of each
plan compiled afresh (``make_step_kernel(plan, cache=False)``: a kernel loaded from numba's disk
cache keeps no assembly), run one short step on the test's scene, its assembly's lines counted.

Run as a child process, started by ``tests/conftest.py`` as soon as test_plan.py is collected,
so that its compiles (about 25 s each, one core) overlap the tests that run before it. Its
caller gives it a private, empty ``NUMBA_CACHE_DIR``: the kernels the step kernel calls are
compiled afresh too, so every run counts code built the same way, whatever the shared cache
holds.

One JSON line per plan on stdout: {"plan": {field: value}, "lines": count}.

    NUMBA_CACHE_DIR=$(mktemp -d) python tests/engine/plan_asm.py
"""
from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # this tree's code and tests

from sawtooth_twin import Scene  # noqa: E402
from sawtooth_twin.engine.kernels.step import make_step_kernel  # noqa: E402
from sawtooth_twin.engine.plan import Plan  # noqa: E402
from sawtooth_twin.engine.simulator import Simulator  # noqa: E402
from tests.support import scene_dict  # noqa: E402

FULL = scene_dict(
    particles={"fill": 0.5},
    contacts={"particle": {"k_n": 1e4, "gamma_n": 5e3}, "wall": {"k_n": 1e4, "gamma_n": 1.3e4}},
    base={"mu_s": 0.5, "mu_d": 0.4}, drive={"amplitude": 0.0075, "frequency": 5.0},
    channel={"shape": "sawtooth", "cells": 2, "passage_width": 0.016, "depth": 0.0254})
BLOCKS = ("base", "walls", "drive", "observe", "resort")


def compared_plans(block: str) -> tuple[Plan, Plan]:
    """(without ``block``, with it). Compared without the re-sort (unless it is the block): its
    permutation code, about 4000 lines that LLVM inlines, shifts the kernel's layout by more
    than the drive term's 20."""
    full = dataclasses.replace(Plan.of(Scene.from_dict(FULL)), resort=block == "resort")
    return dataclasses.replace(full, **{block: False}), full


def machine_code_size(plan: Plan) -> int:
    """Lines of assembly of the step kernel compiled afresh for ``plan``."""
    fresh = make_step_kernel(plan, cache=False)
    Simulator(Scene.from_dict(FULL), plan=plan, kernel=fresh).run(1e-4)
    (sig,) = fresh.signatures
    return fresh.inspect_asm(sig).count("\n")


def main() -> None:
    plans = dict.fromkeys(p for block in BLOCKS for p in compared_plans(block))  # in order, once
    for plan in plans:
        print(json.dumps({"plan": dataclasses.asdict(plan), "lines": machine_code_size(plan)}),
              flush=True)


if __name__ == "__main__":
    main()
