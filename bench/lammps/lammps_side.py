# SPDX-License-Identifier: MIT
"""Run LAMMPS (``lmp``) on a workload, one core, and read back its timing and snapshots."""
from __future__ import annotations

import os
import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

from .analysis import pair_rows, parse_lammps_log, read_lammps_dump
from .workload import Workload

LMP = "lmp"


def lammps_binary() -> str | None:
    """Path of the LAMMPS executable, or None when it is not installed."""
    return shutil.which(LMP)


@dataclass
class LammpsRun:
    """seconds: LAMMPS's own "Loop time" of the production run minus its Output section (the
    snapshot dumps, which the engine's timing leaves out too) [s]; loop_time: the whole Loop
    time [s]; sections: its task timing breakdown {Pair, Neigh, Comm, Output, Modify, Other:
    seconds}; rows: observables of each snapshot pair; warmup_loop_time [s]; cpu_seconds:
    ``seconds`` times LAMMPS's "% CPU use" of the loop (the CPU time it used itself)."""
    steps: int
    seconds: float
    loop_time: float
    sections: dict
    warmup_loop_time: float
    cpu_seconds: float
    neighbour_builds: int | None
    rows: list = field(default_factory=list)
    version: str = ""


def run_lammps(w: Workload, workdir: Path, *, warmup_steps: int, steps: int, sample_every: int,
               burst: int, core: int | None = None, keep_dump: bool = False) -> LammpsRun:
    """Write the data file and input into ``workdir``, run ``lmp`` on one core (``taskset -c
    core`` when given; one MPI rank, one OpenMP thread) and analyse its log and dump."""
    exe = lammps_binary()
    if exe is None:
        raise FileNotFoundError("LAMMPS is not installed: no 'lmp' on PATH "
                                "(Debian: apt-get install lammps)")
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "data.lmp").write_text(w.lammps_data())
    (workdir / "in.lmp").write_text(w.lammps_input(
        data_file="data.lmp", dump_file="snap.dump", warmup_steps=warmup_steps, steps=steps,
        sample_every=sample_every, burst=burst))
    cmd = [exe, "-in", "in.lmp", "-log", "log.lammps", "-screen", "none", "-nocite"]
    if core is not None and shutil.which("taskset"):
        cmd = ["taskset", "-c", str(core)] + cmd
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    proc = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True)
    log = (workdir / "log.lammps").read_text() if (workdir / "log.lammps").exists() else ""
    if proc.returncode != 0:
        errors = [ln for ln in log.splitlines() if ln.startswith("ERROR")]
        raise RuntimeError(f"lmp failed (exit {proc.returncode}) in {workdir}: "
                           f"{errors[-1] if errors else proc.stderr.strip()[-500:]}")
    runs = parse_lammps_log(log)
    if len(runs) != 2 or runs[1]["steps"] != steps:
        raise RuntimeError(f"{workdir}/log.lammps: expected a warm-up and a {steps}-step run, "
                           f"found {[r['steps'] for r in runs]}")
    prod = runs[1]
    rows = pair_rows(read_lammps_dump(str(workdir / "snap.dump")), w, burst)
    if not keep_dump:
        (workdir / "snap.dump").unlink()
    version = log.splitlines()[0] if log else ""
    seconds = prod["loop_time"] - prod["sections"].get("Output", 0.0)
    return LammpsRun(steps=steps, seconds=seconds, loop_time=prod["loop_time"],
                     cpu_seconds=seconds * (prod["cpu_fraction"] or 1.0),
                     sections=prod["sections"],
                     warmup_loop_time=runs[0]["loop_time"],
                     neighbour_builds=prod["neighbor_builds"], rows=rows, version=version)
