"""Compile the suite's step kernels ahead into numba's cache, on the core the tests leave free.

With a cold numba cache every kernel shape (a :class:`Plan`) costs about 20 s of one core the
first time a test builds a Simulator for it, and the suite is one process: most of its cold
run is compiling, one plan after the other. tests/conftest.py starts this file as a child
process at collection when the cache holds no step kernel; it compiles the plans the collected
tests will need into the shared cache, last-needed first, while the tests compile the
first-needed ones themselves. A test that reaches a plan the child has saved loads it (numba
checks its cache when a kernel is first called); one that reaches it earlier compiles it as
before. Concurrent saves are safe: ``kernels/jit.py`` locks numba's index update. numba keys a
cached kernel on its bytecode, its closure (the plan's flags) and its argument types, so a test
loads exactly what it would have compiled; a plan missing from PLANS costs time only.

    python tests/kernel_prefetch.py PARENT_PID 'PLAN_JSON' ...
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# (test modules that build Simulators for the plan, plan fields), from a probe of the suite
# (every compiled_kernel call, with the test that made it). Left out: the standard scene's
# gear5 plan, which the command-line and ROS programs compile into the shared cache first.
PLANS: list[tuple[tuple[str, ...], dict]] = [
    (("tests/bench/test_lammps_crosscheck.py",),
     dict(method="gear5", pairs=True, walls=True, base=False, drive=True)),
    (("tests/bench/test_lammps_crosscheck.py",),
     dict(method="verlet", pairs=True, walls=True, base=False, drive=True)),
    (("tests/engine/test_settle.py",),
     dict(method="gear5", pairs=True, walls=True, base=False, drive=True, settle=True)),
    (("tests/engine/test_settle.py",),
     dict(method="verlet", pairs=True, walls=True, base=False, drive=True, settle=True)),
    (("tests/engine/test_base_friction.py", "tests/engine/test_stability.py"),
     dict(method="gear5", pairs=False, walls=False, base=True, drive=True)),
    (("tests/engine/test_base_friction.py",),
     dict(method="verlet", pairs=False, walls=False, base=True, drive=True)),
    (("tests/engine/test_base_friction.py",),
     dict(method="gear5", pairs=False, walls=False, base=True, drive=False)),
    (("tests/engine/test_base_friction.py",),
     dict(method="verlet", pairs=False, walls=False, base=True, drive=False)),
    (("tests/engine/test_collisions.py", "tests/engine/test_resort.py",
      "tests/engine/test_stability.py", "tests/studies/test_accuracy.py"),
     dict(method="gear5", pairs=True, walls=False, base=False, drive=False)),
    (("tests/engine/test_collisions.py", "tests/engine/test_resort.py",
      "tests/studies/test_accuracy.py"),
     dict(method="verlet", pairs=True, walls=False, base=False, drive=False)),
    (("tests/engine/test_collisions.py", "tests/engine/test_energy.py",
      "tests/studies/test_accuracy.py"),
     dict(method="gear5", pairs=False, walls=True, base=False, drive=False)),
    (("tests/engine/test_collisions.py", "tests/studies/test_accuracy.py"),
     dict(method="verlet", pairs=False, walls=True, base=False, drive=False)),
    (("tests/engine/test_energy.py", "tests/engine/test_neighbours.py",
      "tests/engine/test_resort.py", "tests/engine/test_scene.py"),
     dict(method="gear5", pairs=True, walls=True, base=False, drive=False)),
    (("tests/engine/test_energy.py",),
     dict(method="verlet", pairs=True, walls=True, base=False, drive=False)),
    (("tests/engine/test_resort.py",),
     dict(method="gear5", pairs=True, walls=True, base=True, drive=True, resort=False)),
    (("tests/engine/test_resort.py", "tests/engine/test_subnormals.py",
      "tests/studies/test_accuracy.py", "tests/studies/test_paper_figures.py"),
     dict(method="verlet", pairs=True, walls=True, base=True, drive=True)),
    (("tests/engine/test_resort.py",),
     dict(method="verlet", pairs=True, walls=True, base=True, drive=True, resort=False)),
    (("tests/engine/test_resort.py",),
     dict(method="gear5", pairs=True, walls=False, base=False, drive=False, resort=False)),
    (("tests/engine/test_resort.py",),
     dict(method="verlet", pairs=True, walls=False, base=False, drive=False, resort=False)),
    (("tests/engine/test_scene.py", "tests/engine/test_subnormals.py"),
     dict(method="gear5", pairs=True, walls=True, base=True, drive=False)),
    (("tests/engine/test_subnormals.py",),
     dict(method="verlet", pairs=True, walls=True, base=True, drive=False)),
    (("tests/engine/test_stage_cycles.py",),
     dict(method="gear5", pairs=True, walls=True, base=True, drive=True, profile=True)),
]


def full_fields(fields: dict) -> dict:
    """A PLANS entry as every field of a Plan (periodic with the walls, as Plan.of does;
    observe, flush and resort as a Simulator's defaults unless given; settle off unless
    given, as for the small scenes of :func:`scene_for`)."""
    return {"periodic": fields["walls"], "observe": True, "flush": True, "resort": True,
            "settle": False, **fields}


def scene_for(fields: dict):
    """A small scene whose plan has exactly the blocks of ``fields``: steel spheres (two when
    the plan has sphere-sphere contacts), in a straight periodic corridor if it has walls."""
    from sawtooth_twin import Scene
    from tests.support import TABLE_I, scene_dict

    f = full_fields(fields)
    blocks: dict = {"integrator": {"method": f["method"]}}
    positions = [[-0.01, 0.03], [0.01, 0.06]] if f["pairs"] else [[0.0, 0.05]]
    blocks["particles"] = {"positions": positions}
    contacts = {}
    if f["pairs"]:
        contacts["particle"] = {"k_n": TABLE_I["k_n"], "gamma_n": TABLE_I["gamma_n"]}
    if f["walls"]:
        contacts["wall"] = {"k_n": TABLE_I["k_nw"], "gamma_n": TABLE_I["gamma_nw"]}
        blocks["channel"] = {"shape": "straight", "width": 0.05, "length": 0.1}
    if contacts:
        blocks["contacts"] = contacts
    if f["base"]:
        blocks["base"] = {"mu_s": TABLE_I["mu_s"], "mu_d": TABLE_I["mu_d"]}
    if f["drive"]:
        blocks["drive"] = {"amplitude": 0.0075, "frequency": 5.0}
    return Scene.from_dict(scene_dict(**blocks))


def compile_plan(fields: dict) -> None:
    """Compile (or load) the plan's step kernel: a Simulator built for it makes the kernel's
    first call, which compiles it and saves it into numba's cache."""
    from sawtooth_twin.engine.plan import Plan
    from sawtooth_twin.engine.simulator import Simulator

    plan = Plan(**full_fields(fields))
    sim = Simulator(scene_for(fields), plan=plan)
    assert sim.plan == plan, (sim.plan, plan)


def main(argv: list[str]) -> None:
    parent = int(argv[0])
    os.nice(10)  # the tests' own compiles come first when the cores are busy
    for fields in map(json.loads, argv[1:]):
        if os.getppid() != parent:  # the test run is gone
            return
        try:
            compile_plan(fields)
        except Exception:  # the tests compile it themselves; say why on stderr
            traceback.print_exc()


def plans_for(modules: list[str]) -> list[dict]:
    """PLANS entries some of ``modules`` (the collected tests' modules in collection order, one
    per test) use, in the order they first do."""
    first: dict[str, int] = {}
    for i, m in enumerate(modules):
        first.setdefault(m, i)
    used = [(min(first[m] for m in ms if m in first), fields)
            for ms, fields in PLANS if any(m in first for m in ms)]
    return [fields for _, fields in sorted(used, key=lambda u: u[0])]


def cache_is_cold() -> bool:
    """Whether numba's cache holds no step kernel at all (a clean clone, or kernels edited:
    jit.py names the folder after their sources). Only then is compiling ahead worth a core:
    from a warm cache a test loads a kernel in seconds."""
    import numba.core.config

    import sawtooth_twin.engine.kernels.jit  # noqa: F401  (sets the cache folder)

    folder = Path(numba.core.config.CACHE_DIR)
    return not any(folder.glob("**/step.make_step_kernel.*run_steps-*.nbi"))


def start(modules: list[str]) -> subprocess.Popen | None:
    """This file as a child process compiling the plans ``modules`` need, last-needed first
    (the tests start at the front), or None if the cache is warm or one plan is all."""
    plans = plans_for(modules)
    if len(plans) < 2 or not cache_is_cold():
        return None
    return subprocess.Popen(
        [sys.executable, "tests/kernel_prefetch.py", str(os.getpid()),
         *map(json.dumps, reversed(plans))], cwd=ROOT, stdout=subprocess.DEVNULL)


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))  # this tree's code and tests
    main(sys.argv[1:])
