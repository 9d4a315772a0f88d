# SPDX-License-Identifier: MIT
"""The Dask runner the studies share: a local cluster of single-threaded worker processes (one
per core by default) or the workers of an existing scheduler, tasks submitted at once and
handed back as they finish, under one progress bar.

Single-threaded processes: the engine is a numba loop on one core, and each worker process
compiles (or loads from numba's disk cache) a kernel once per Plan; the package must be
importable on the workers of a remote scheduler.
"""
from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Iterator
from typing import TYPE_CHECKING, Any, TypeVar

from tqdm import tqdm

from ..dependencies import require
from ..errors import SceneError

if TYPE_CHECKING:  # types only: dask is optional (dependencies.OPTIONAL)
    from dask.distributed import Client, Future

T = TypeVar("T")


def default_workers() -> int:
    """One worker per core this process may use."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()


def run_tasks(fn: Callable[[T], Any], tasks: Iterable[T], *, workers: int | None = None,
              scheduler: str | None = None, key: Callable[[T], str] | None = None,
              priority: Callable[[T], int] | None = None,
              weight: Callable[[T], float] | None = None,
              label: Callable[[T], str] | None = None,
              before: Callable[[Client], None] | None = None,
              during: Callable[[], None] | None = None, progress: bool = True,
              desc: str = "", unit: str = "task") -> Iterator[tuple[T, Future]]:
    """``fn(task)`` of every task on Dask; yields (task, finished future) in the order they
    finish (a future whose worker died has ``status`` other than "finished").

    workers: local worker processes (default: one per core, at most one per task); scheduler:
    the address of an existing scheduler instead (``tcp://host:port``; SceneError when it
    cannot be reached). key, priority: of each task's future; weight: a task's share of the
    progress bar (default 1), label: shown beside it; before(client): work for the cluster
    before the tasks are submitted (e.g. compiling kernels on every worker); during(): work
    for this process once they are (it runs while the workers do).
    """
    distributed = require("dask.distributed")
    tasks = list(tasks)
    if workers is not None and workers < 1:
        raise SceneError(f"workers = {workers}; allowed: an integer >= 1")
    if not tasks:
        return
    cluster = None
    if scheduler is None:
        cluster = distributed.LocalCluster(n_workers=workers or min(default_workers(), len(tasks)),
                               threads_per_worker=1, processes=True, dashboard_address=None)
    try:
        client = distributed.Client(cluster if cluster is not None else scheduler)
    except (OSError, ValueError) as exc:  # unreachable, or not an address
        if cluster is not None:
            cluster.close()
        raise SceneError(f"cannot reach the Dask scheduler {scheduler!r} (allowed: "
                         f"tcp://HOST:PORT of a running scheduler): {exc}") from exc
    total = sum(weight(t) for t in tasks) if weight else len(tasks)
    try:
        if before is not None:
            before(client)
        futures = {client.submit(fn, t, pure=False,
                                 **({"key": key(t)} if key else {}),
                                 **({"priority": priority(t)} if priority else {})): t
                   for t in tasks}
        if during is not None:
            during()
        with tqdm(total=total, unit=unit, unit_scale=weight is not None, disable=not progress,
                  smoothing=0.05 if weight else 0.1, desc=desc) as bar:
            for fut in distributed.as_completed(futures):
                task = futures[fut]
                yield task, fut
                fut.release()
                if label is not None:
                    bar.set_postfix_str(label(task), refresh=False)
                bar.update(weight(task) if weight else 1)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
