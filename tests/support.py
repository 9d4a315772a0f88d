# SPDX-License-Identifier: MIT
"""What tests share besides fixtures: the repository's root, the paper's Table I steel spheres
(radius, density, mass and contact constants, the numbers the physics checks are written
against), a minimal scene dict, a recorder killed by SIGKILL and an .rrd read back with
rerun's own reader. Plain values and one builder, imported by the tests that
need them at import time (parametrize lists, module constants) as well as in their bodies."""
from __future__ import annotations

import copy
import os
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent  # the repository
R = 0.006  # [m]
RHO = 7870.0  # [kg/m^3]
MASS = RHO * 4.0 / 3.0 * np.pi * R ** 3  # [kg]
TABLE_I = {"k_n": 1.0e4, "gamma_n": 5.0e3, "k_nw": 1.0e4, "gamma_nw": 1.3e4,
           "mu_s": 0.5, "mu_d": 0.4}  # [N/m], [1/s], friction


def scene_dict(**blocks) -> dict:
    """A minimal scene dict: steel spheres, gear5 at 1e-5 s, plus the given blocks."""
    d = {"seed": 0, "particles": {"radius": R, "density": RHO},
         "integrator": {"method": "gear5", "dt": 1.0e-5}}
    for key, value in blocks.items():
        if key == "particles":
            d["particles"] = {**d["particles"], **value}
        elif key == "integrator":
            d["integrator"] = {**d["integrator"], **value}
        else:
            d[key] = copy.deepcopy(value)
    return d


def kill_writer_when(script: Path, path: Path, done, *, timeout: float) -> int:
    """Run ``script path`` with this tree's code (it prints its recorder's flushed-chunk count
    after every write), SIGKILL it once ``done(flushed, seconds since the first flush)`` holds,
    and return the last count. Fails if the writer dies, or does not get there within
    ``timeout`` [s] (start-up included)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(  # this tree's code, not an install
        [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])])}
    proc = subprocess.Popen([sys.executable, str(script), str(path)], stdout=subprocess.PIPE,
                            text=True, cwd=ROOT, env=env)
    try:
        flushed, first, give_up = 0, None, time.monotonic() + timeout
        while not done(flushed, 0.0 if first is None else time.monotonic() - first):
            line = proc.stdout.readline()  # one line per write: never blocks long
            assert line, f"writer died (status {proc.poll()})"
            flushed = int(line)
            if flushed > 0 and first is None:
                first = time.monotonic()
            assert time.monotonic() < give_up, f"the writer got to {flushed} flushes only"
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.kill()
        proc.wait()
        proc.stdout.close()
    assert proc.returncode == -signal.SIGKILL
    return flushed


def read_rrd(path: Path) -> dict[str, list[tuple[int | None, dict]]]:
    """entity path -> rows (sim_time [ns] or None for static, {component: values}), read with
    rerun's own reader (a file a killed server left without its footer too)."""
    from rerun.chunk import RrdReader  # rerun loads only for the tests that read .rrd files

    out: dict[str, list] = {}
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", "RRD file has no footer")
        reader = RrdReader(path)
    for chunk in reader.stream():
        batch = chunk.to_record_batch()
        names = [n for n in batch.schema.names if ":" in n]
        times = (batch.column("sim_time").cast("int64").to_pylist()
                 if "sim_time" in batch.schema.names else [None] * batch.num_rows)
        cols = {n: batch.column(n).to_pylist() for n in names}
        for row, t in enumerate(times):
            out.setdefault(chunk.entity_path, []).append(
                (t, {n: cols[n][row] for n in names if cols[n][row] is not None}))
    return out


def kept_values(path: Path) -> tuple[list[float], bool]:
    """The Float64 values in the MCAP file ``path`` (mcap's own stream reader, CRCs checked),
    and whether it ends exactly at a record boundary (the reader then stops at the end, not
    inside a record)."""
    from mcap.exceptions import EndOfFile  # ROS and mcap only for the tests that read files
    from mcap.records import Message
    from mcap.stream_reader import StreamReader
    from rclpy.serialization import deserialize_message
    from std_msgs.msg import Float64

    values = []
    with open(path, "rb") as f:
        try:
            for record in StreamReader(f, validate_crcs=True).records:
                if isinstance(record, Message):
                    values.append(deserialize_message(record.data, Float64).data)
        except EndOfFile:
            return values, f.tell() == path.stat().st_size
    return values, True
