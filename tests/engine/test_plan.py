"""A scene leaves out what it does not need: the compiled kernel has no code for it."""
import dataclasses
import functools

import pytest

from sawtooth_twin import Scene
from sawtooth_twin.engine.kernels.step import make_step_kernel
from sawtooth_twin.engine.plan import Plan
from sawtooth_twin.engine.simulator import Simulator
from tests.support import scene_dict

FULL = scene_dict(
    particles={"fill": 0.5},
    contacts={"particle": {"k_n": 1e4, "gamma_n": 5e3}, "wall": {"k_n": 1e4, "gamma_n": 1.3e4}},
    base={"mu_s": 0.5, "mu_d": 0.4}, drive={"amplitude": 0.0075, "frequency": 5.0},
    channel={"shape": "sawtooth", "cells": 2, "passage_width": 0.016, "depth": 0.0254})


def test_plan_follows_the_blocks():
    full = Plan.of(Scene.from_dict(FULL))
    assert full == Plan("gear5", True, True, True, True, True, True)
    bare = Plan.of(Scene.from_dict(scene_dict(particles={"positions": [[0, 0], [0.1, 0]]},
                                              integrator={"method": "verlet"})))
    assert bare == Plan("verlet", False, False, False, False, False, True)


@functools.lru_cache(maxsize=None)
def machine_code_size(plan: Plan) -> int:
    """Lines of assembly of the step kernel compiled afresh for ``plan`` (a kernel loaded from
    numba's disk cache keeps no assembly)."""
    fresh = make_step_kernel(plan, cache=False)
    Simulator(Scene.from_dict(FULL), plan=plan, kernel=fresh).run(1e-4)
    (sig,) = fresh.signatures
    return fresh.inspect_asm(sig).count("\n")


@pytest.mark.parametrize("block", ["base", "walls", "drive", "observe", "resort"])
def test_absent_block_is_absent_code(block):
    # Compared without the re-sort (unless it is the block): its permutation code, about 4000
    # lines that LLVM inlines, shifts the kernel's layout by more than the drive term's 20.
    full = dataclasses.replace(Plan.of(Scene.from_dict(FULL)), resort=block == "resort")
    without = dataclasses.replace(full, **{block: False})
    assert machine_code_size(without) < machine_code_size(full)
