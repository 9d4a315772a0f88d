# SPDX-License-Identifier: MIT
"""Sweeps on Dask: every run of a spec (``spec.py``) not yet in its CSV (``store.py``), run by
the one-run protocol (``protocol.py``) on the shared runner (``runner.py``), each row appended
as its run finishes. A task Dask could not finish (a worker died) is reported, not written, so
a rerun redoes it."""
from __future__ import annotations

import csv
import time
from collections.abc import Mapping
from contextlib import closing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .failures import one_line
from .protocol import ADDED_COLUMNS, run_one
from .runner import run_tasks
from .spec import SpecError, SweepSpec
from .store import csv_cell, prepare_csv


@dataclass(frozen=True)
class SweepSummary:
    """What :func:`run_sweep` did: ``total`` runs in the spec, ``skipped`` already in the CSV,
    ``executed`` rows written now (by status in ``statuses``), ``lost``: one message per task
    Dask could not finish (a worker died; not written, so a rerun redoes it); ``wall_time`` [s].
    """
    path: Path
    total: int
    skipped: int
    executed: int
    lost: tuple
    statuses: dict
    wall_time: float


def run_sweep(spec: SweepSpec, out: str | Path, *, scheduler: str | None = None,
              workers: int | None = None, integrator: Mapping[str, Any] | None = None,
              progress: bool = True) -> SweepSummary:
    """Run every task of ``spec`` not yet in the CSV ``out`` and append their rows.

    scheduler: address of an existing Dask scheduler (``tcp://host:port``); else a LocalCluster
    of ``workers`` single-threaded processes (default: one per core) lives for this call.
    integrator: {method, dt} override for every run (the hook for cheaper settings).
    """
    if workers is not None and workers < 1:
        raise SpecError(f"workers = {workers}; allowed: an integer >= 1")
    t0 = time.perf_counter()
    out = Path(out)
    tasks = spec.tasks(integrator)
    fields = spec.fieldnames
    done = prepare_csv(out, fields, addable=ADDED_COLUMNS)
    todo = [t for t in tasks if t.run_id not in done]
    statuses: dict[str, int] = {}
    lost: list[str] = []
    if todo:
        with open(out, "a", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore",
                                    lineterminator="\n")
            finished = closing(run_tasks(run_one, todo, workers=workers, scheduler=scheduler,
                                         key=lambda t: f"sweep-{t.run_id}", progress=progress,
                                         desc=f"{spec.name} ({len(done)} already in "
                                              f"{out.name})", unit="run"))
            with finished as results:
                for _, fut in results:
                    if fut.status != "finished":  # the worker died, or was cancelled
                        why = "cancelled" if fut.cancelled() else repr(fut.exception())
                        lost.append(one_line(f"{fut.key}: {why}"))
                    else:
                        row = fut.result()
                        writer.writerow({k: csv_cell(v) for k, v in row.items()})
                        fh.flush()
                        statuses[row["status"]] = statuses.get(row["status"], 0) + 1
    return SweepSummary(path=out, total=len(tasks), skipped=len(tasks) - len(todo),
                        executed=sum(statuses.values()), lost=tuple(lost), statuses=statuses,
                        wall_time=time.perf_counter() - t0)
