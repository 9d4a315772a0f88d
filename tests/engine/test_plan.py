# SPDX-License-Identifier: MIT
"""A scene leaves out what it does not need: the compiled kernel has no code for it."""
import dataclasses

import pytest

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.engine.plan import Plan
from sawtooth_twin.engine.simulator import compiled_kernel
from tests.support import scene_dict

FULL = scene_dict(
    particles={"fill": 0.5},
    contacts={"particle": {"k_n": 1e4, "gamma_n": 5e3}, "wall": {"k_n": 1e4, "gamma_n": 1.3e4}},
    base={"mu_s": 0.5, "mu_d": 0.4}, drive={"amplitude": 0.0075, "frequency": 5.0},
    channel={"shape": "sawtooth", "cells": 2, "passage_width": 0.016, "depth": 0.0254})
BLOCKS = ("base", "walls", "drive", "observe", "resort")


def test_plan_follows_the_blocks():
    full = Plan.of(Scene.from_dict(FULL))
    assert full == Plan("gear5", True, True, True, True, True, True)
    bare = Plan.of(Scene.from_dict(scene_dict(particles={"positions": [[0, 0], [0.1, 0]]},
                                              integrator={"method": "verlet"})))
    assert bare == Plan("verlet", False, False, False, False, False, True)


def compared_plans(block: str) -> tuple[Plan, Plan]:
    """(without ``block``, with it). Compared without the re-sort (unless it is the block): its
    permutation code shifts the kernel's layout by more than the drive term's few
    instructions."""
    full = dataclasses.replace(Plan.of(Scene.from_dict(FULL)), resort=block == "resort")
    return dataclasses.replace(full, **{block: False}), full


def code_size(plan: Plan) -> int:
    """Instructions of the step kernel of ``plan`` (with the kernels it calls): the optimized
    LLVM module its machine code is generated from, as the engine compiles it or loads it from
    the cache (which keeps that module beside the machine code, for linking)."""
    Simulator(Scene.from_dict(FULL), plan=plan).run(1e-4)
    kernel = compiled_kernel(plan)
    (sig,) = kernel.signatures
    module = kernel.overloads[sig].library._get_module_for_linking()
    return sum(len(list(b.instructions)) for f in module.functions for b in f.blocks)


@pytest.mark.parametrize("block", BLOCKS)
def test_absent_block_is_absent_code(block):
    without, full = compared_plans(block)
    assert code_size(without) < code_size(full)


def test_a_scene_that_differs_only_in_constants_compiles_nothing():
    """Radius, density, contact constants, fill, cells, channel lengths and angles, drive, dt
    and seed are run-time values: one kernel serves them all, compiled (or loaded) once."""
    scene = Scene.from_dict(FULL)
    Simulator(scene)
    kernel = compiled_kernel(Plan.of(scene))
    variants = [
        scene_dict(particles={"fill": 0.3, "radius": 0.005, "density": 7000.0},
                   contacts={"particle": {"k_n": 2e4, "gamma_n": 1e3},
                             "wall": {"k_n": 5e3, "restitution": 0.7, "at_speed": 0.1}},
                   base={"mu_s": 0.3, "mu_d": 0.2, "gravity": 9.0},
                   drive={"amplitude": 0.005, "frequency": 8.0},
                   channel={"shape": "sawtooth", "cells": 3, "passage_width": 0.014,
                            "depth": 0.02, "alpha_deg": 10.0, "beta_deg": 60.0, "shift": 0.3},
                   integrator={"dt": 5e-6}),
        {**FULL, "seed": 7},
    ]
    for data in variants:
        compiles = []
        sim = Simulator(Scene.from_dict(data), on_compile=compiles.append)
        sim.run(1e-3)
        assert compiles == [] and sim.plan == Plan.of(scene)
    assert len(kernel.signatures) == 1
