# SPDX-License-Identifier: MIT
"""``sawtooth-twin compile``: build the engine's kernels for scenes ahead of their first run.

A scene shape's step kernel compiles the first time it runs on a machine and is cached on disk
afterwards (``engine/kernels/jit.py``). ``make venv`` runs this for the shipped scenes, so that
the first ``make run``, ``simulate`` or ``twin_node`` loads its kernel instead of compiling it;
a lab can run it for its own scenes (before a launch, in an image build). The kernels compile
in parallel processes (numba compiles one kernel at a time per process).
"""
from __future__ import annotations

import argparse
import os
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from multiprocessing import get_context

from ..engine.integrators import METHODS


def add_parser(sub) -> None:
    """Register ``compile``."""
    com = sub.add_parser("compile", help="compile (or find cached) the engine's kernels for "
                                         "scenes, ahead of their first run")
    com.add_argument("scenes", nargs="*",
                     help="scene files or names in config/scenes (default: every shipped scene)")
    com.add_argument("--methods", nargs="+", choices=METHODS, default=list(METHODS),
                     help="integrators to build each scene's kernel for (default: all)")
    com.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                     help="processes compiling at once (default: one per core)")
    com.set_defaults(func=run)


def _build(path: str, method: str) -> tuple[bool, float]:
    """(compiled, seconds): build a Simulator of the scene at ``path`` with ``method``, which
    compiles its kernel or loads it from the cache."""
    # the engine (numba) loads in the worker processes only
    from ..engine.scene import Scene
    from ..engine.simulator import Simulator

    scene = Scene.from_yaml(path)
    scene = scene.with_changes(integrator=replace(scene.integrator, method=method))
    compiled = []
    t0 = time.perf_counter()
    Simulator(scene, on_compile=compiled.append)
    return bool(compiled), time.perf_counter() - t0


def run(args: argparse.Namespace) -> int:
    """0 when every kernel is built; a scene that cannot be loaded ends it with status 2 and
    one line (``cli.main``)."""
    # the engine loads only for the subcommands that run it
    from ..engine.plan import Plan
    from ..engine.scene import Scene
    from ..errors import SceneError
    from ..resources import config_dirs, find_scene

    if args.jobs < 1:
        raise SceneError(f"compile: --jobs = {args.jobs}; allowed: an integer >= 1")
    names = args.scenes or sorted({p.stem for d in config_dirs()
                                   for p in (d / "scenes").glob("*.yaml")})
    jobs: dict[Plan, tuple[str, str, str]] = {}  # one build per distinct kernel
    for name in names:
        path = find_scene(name)
        scene = Scene.from_yaml(path)
        for method in args.methods:
            plan = Plan.of(scene.with_changes(integrator=replace(scene.integrator,
                                                                 method=method)))
            jobs.setdefault(plan, (name, str(path), method))
    print(f"sawtooth-twin compile: {len(jobs)} kernel(s) for {', '.join(names)} "
          f"({', '.join(args.methods)}), {min(args.jobs, len(jobs))} at a time", flush=True)
    with ProcessPoolExecutor(max_workers=min(args.jobs, len(jobs)),
                             mp_context=get_context("spawn")) as pool:
        futures = {plan: pool.submit(_build, path, method)
                   for plan, (_, path, method) in jobs.items()}
        for plan, future in futures.items():
            name, _, method = jobs[plan]
            compiled, seconds = future.result()
            what = "compiled" if compiled else "found in the cache"
            print(f"  {name} ({method}): {what}, {seconds:.1f} s", flush=True)
    return 0
