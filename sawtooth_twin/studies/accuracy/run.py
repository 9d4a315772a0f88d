# SPDX-License-Identifier: MIT
"""Running the accuracy study: every task of its studies on the shared Dask runner (each
kernel shape compiled once on the workers first, the longest tasks first) or, with
``workers=0``, here in order; then each study's rows."""
from __future__ import annotations

import math
import time
from contextlib import closing
from typing import Any, Sequence

from tqdm import tqdm

from ...engine.plan import Plan
from ...engine.scene import Scene
from ...engine.simulator import Simulator
from ..runner import run_tasks
from .analysis import Row, Study
from .cases import CollisionTask, with_integrator


def execute(task: Any) -> dict:
    """Run one task (the function Dask workers call)."""
    return task.run()


def warm(scene: dict) -> float:
    """Compile (or load) the kernel of ``scene``'s shape in this worker; returns seconds."""
    t0 = time.perf_counter()
    Simulator(Scene.from_dict(scene), check=False).run_steps(1)
    return time.perf_counter() - t0


def kernel_shapes(studies: Sequence[Study]) -> list[dict]:
    """One small scene per kernel shape the tasks will need."""
    seen, tried, out = set(), set(), []
    for study in studies:
        for t in study.tasks:
            scenes = ([c.scene for c in t.cases] if isinstance(t, CollisionTask)
                      else [t.scene])
            for s in scenes:
                if (id(s), t.method) in tried:  # same scene dict, same integrator: same shape
                    continue
                tried.add((id(s), t.method))
                data = with_integrator(s, t.method, t.dt)
                plan = Plan.of(Scene.from_dict(data))
                if plan not in seen:
                    seen.add(plan)
                    out.append(data)
    return out


def run_studies(studies: Sequence[Study], *, workers: int | None = None,
                progress: bool = True) -> list[Row]:
    """Run every task of ``studies`` and return their rows, study by study.

    workers: local Dask worker processes (default: one per core); 0 runs the tasks here, in
    order. The progress bar counts particle-steps (a task's planned steps x spheres)."""
    if workers is not None and workers < 0:
        raise ValueError(f"workers = {workers}; allowed: 0 (this process) or more")
    tasks = [(i, t) for i, s in enumerate(studies) for t in s.tasks]
    results: dict[int, list] = {i: [None] * len(s.tasks) for i, s in enumerate(studies)}
    index = {id(t): k for s in studies for k, t in enumerate(s.tasks)}

    def prepare() -> None:  # the references, computed here while the workers run
        for s in studies:
            if s.prepare:
                s.prepare()

    if workers == 0:
        with tqdm(total=sum(t.cost() for _, t in tasks), unit="ps", unit_scale=True,
                  disable=not progress, smoothing=0.05, desc="accuracy") as bar:
            for i, t in tasks:
                bar.set_postfix_str(t.label)
                results[i][index[id(t)]] = execute(t)
                bar.update(t.cost())
        prepare()
    else:
        def compile_shapes(client: Any) -> None:
            # each kernel shape compiled once, spread over the workers, before the timed runs
            client.gather([client.submit(warm, s, pure=False) for s in kernel_shapes(studies)])

        study_of = {id(t): i for i, t in tasks}
        # longest first (and prioritised so), so that the last tasks left are short ones
        order = sorted((t for _, t in tasks), key=lambda t: -t.cost())
        finished = run_tasks(execute, order, workers=workers, weight=lambda t: t.cost(),
                             label=lambda t: t.label, before=compile_shapes,
                             priority=lambda t: int(math.log10(t.cost() + 1) * 100),
                             during=prepare, progress=progress, desc="accuracy", unit="ps")
        with closing(finished) as done:
            for t, fut in done:
                results[study_of[id(t)]][index[id(t)]] = fut.result()
    rows = []
    for i, s in enumerate(studies):
        rows += s.summarize(results[i])
    return rows
