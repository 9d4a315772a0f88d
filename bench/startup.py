# SPDX-License-Identifier: MIT
"""Start-up: the time from a new process to its first step, and twin_node's to its first /clock.

Usage (from the repository root):
    .venv/bin/python bench/startup.py [--repeats 3] [--no-node]

Every figure is a fresh Python process. "cold" runs with an empty cache folder
(``XDG_CACHE_HOME`` pointing at a new directory: no compiled kernel, no packed cell: a machine's
first run); "warm" with the folder a cold run filled. The engine's start-up is split into
import (the package, ``Scene`` and ``Simulator``), scene (the YAML loaded and validated, its
cell packed or the packing loaded), build (``Simulator(scene)``: the step kernel compiled or
loaded from the cache, the state set up, the first accelerations) and first step. Scenes: the
standard one with gear5 and verlet, and the standard one with the base block left out (another
kernel: "warm" then has only the standard kernels cached, so it shows what a user who edits
a scene pays, and "again" runs it a second time). ``twin_node`` is timed from its start to the
first /clock message an rclpy subscriber here receives (cold and warm). CPU time is the child's
own (user + system): on a shared machine it moves less than wall time. Medians of
``--repeats`` runs. Writes docs/benchmarks/startup.{md,json}.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench.ab import command_line, save_report  # noqa: E402
from bench.cpu import cpu_model  # noqa: E402

PHASES = ("import", "scene", "build", "first step")
CHILD = """
import json, resource, sys, time
def cpu():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime
marks = [(time.perf_counter(), cpu())]
import dataclasses
from sawtooth_twin import Scene, Simulator
from sawtooth_twin.resources import find_scene
marks.append((time.perf_counter(), cpu()))
scene = Scene.from_yaml(find_scene("standard"))
scene = scene.with_changes(integrator=dataclasses.replace(scene.integrator, method=sys.argv[1]))
if sys.argv[2] == "no-base":
    scene = scene.with_changes(base=None)
marks.append((time.perf_counter(), cpu()))
compiled = []
sim = Simulator(scene, on_compile=compiled.append)
marks.append((time.perf_counter(), cpu()))
sim.run_steps(1)
marks.append((time.perf_counter(), cpu()))
print(json.dumps({"wall": [b[0] - a[0] for a, b in zip(marks, marks[1:])],
                  "cpu": [b[1] - a[1] for a, b in zip(marks, marks[1:])],
                  "compiled": bool(compiled)}))
"""


def engine_start(cache: Path, method: str, variant: str) -> dict:
    """One child process's phases [s] (wall and CPU) with ``cache`` as its cache folder."""
    env = {**os.environ, "XDG_CACHE_HOME": str(cache), "PYTHONPATH": str(ROOT)}
    env.pop("NUMBA_CACHE_DIR", None)
    out = subprocess.run([sys.executable, "-c", CHILD, method, variant], cwd=ROOT, env=env,
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out.splitlines()[-1])


def node_first_clock(cache: Path, domain: int) -> tuple[float, float]:
    """(wall seconds from twin_node's start to the first /clock received, the node's CPU
    seconds by then) with ``cache`` as its cache folder."""
    # ROS only for the node's figure (--no-node leaves it out)
    import rclpy
    import rclpy.executors
    from rclpy.qos import QoSProfile
    from rosgraph_msgs.msg import Clock

    env = {**os.environ, "XDG_CACHE_HOME": str(cache), "PYTHONPATH": str(ROOT),
           "ROS_DOMAIN_ID": str(domain), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    env.pop("NUMBA_CACHE_DIR", None)
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    node = rclpy.create_node("startup_probe", context=context)
    got: list[float] = []
    node.create_subscription(Clock, "/clock", lambda _: got.append(time.perf_counter()),
                             QoSProfile(depth=1))
    executor = rclpy.executors.SingleThreadedExecutor(context=context)
    executor.add_node(node)
    t0 = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "sawtooth_twin.ros.node", "--ros-args",
                             "-p", "real_time_factor:=1.0"], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        while not got and time.perf_counter() - t0 < 600:
            executor.spin_once(timeout_sec=0.05)
            if proc.poll() is not None:
                raise RuntimeError(f"twin_node exited with status {proc.returncode}")
        if not got:
            raise RuntimeError("no /clock within 600 s")
        ticks = os.sysconf("SC_CLK_TCK")
        stat = Path(f"/proc/{proc.pid}/stat").read_text().rsplit(")", 1)[1].split()
        node_cpu = (int(stat[11]) + int(stat[12])) / ticks  # utime + stime of the node
        return got[0] - t0, node_cpu
    finally:
        proc.terminate()
        proc.wait(timeout=60)
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)


def median(runs: list[dict], key: str, i: int) -> float:
    return statistics.median(r[key][i] for r in runs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-node", action="store_true", help="leave out twin_node")
    args = ap.parse_args()
    cpu = cpu_model()
    print(f"CPU: {cpu}; {args.repeats} runs of each", flush=True)
    rows, lines = [], [
        f"`{command_line()}` on {cpu}, {time.strftime('%Y-%m-%d')}; medians of {args.repeats} "
        "fresh processes, wall seconds (CPU seconds of the process in brackets). cold: an "
        "empty cache folder (no compiled kernel, no packed cell); warm: the folder a cold run "
        "filled.", "",
        "| case | cache | " + " | ".join(PHASES) + " | total | kernel compiled |",
        "|---|---|" + "---|" * (len(PHASES) + 2)]

    def report(case: str, cache_state: str, runs: list[dict]) -> None:
        cells = [f"{median(runs, 'wall', i):.2f} ({median(runs, 'cpu', i):.2f})"
                 for i in range(len(PHASES))]
        total = statistics.median(sum(r["wall"]) for r in runs)
        compiled = sum(r["compiled"] for r in runs)
        lines.append(f"| {case} | {cache_state} | " + " | ".join(cells)
                     + f" | {total:.2f} | {compiled} of {len(runs)} |")
        rows.append({"case": case, "cache": cache_state, "runs": runs})
        print(lines[-1], flush=True)

    for method in ("gear5", "verlet"):
        cold, warm, edited, again = [], [], [], []
        for _ in range(args.repeats):
            folder = Path(tempfile.mkdtemp(prefix="startup-"))
            try:
                cold.append(engine_start(folder, method, "standard"))
                warm.append(engine_start(folder, method, "standard"))
                edited.append(engine_start(folder, method, "no-base"))
                again.append(engine_start(folder, method, "no-base"))
            finally:
                shutil.rmtree(folder, ignore_errors=True)
        report(f"standard, {method}", "cold", cold)
        report(f"standard, {method}", "warm", warm)
        report(f"standard without base, {method}", "warm (standard only)", edited)
        report(f"standard without base, {method}", "warm", again)
    if not args.no_node:
        lines += ["", "| twin_node to its first /clock | cache | wall s | node CPU s |",
                  "|---|---|---|---|"]
        domain = 150 + os.getpid() % 50
        for cache_state in ("cold", "warm"):
            runs = []
            for _ in range(args.repeats):
                folder = Path(tempfile.mkdtemp(prefix="startup-node-"))
                try:
                    if cache_state == "warm":
                        node_first_clock(folder, domain)
                    runs.append(node_first_clock(folder, domain))
                finally:
                    shutil.rmtree(folder, ignore_errors=True)
            wall = statistics.median(r[0] for r in runs)
            node_cpu = statistics.median(r[1] for r in runs)
            lines.append(f"| standard scene, gear5 | {cache_state} | {wall:.2f} | "
                         f"{node_cpu:.2f} |")
            rows.append({"case": "twin_node first /clock", "cache": cache_state,
                         "runs": [{"wall": w, "cpu": c} for w, c in runs]})
            print(lines[-1], flush=True)
    save_report("startup", lines, cpu=cpu, command=command_line(), rows=rows)


if __name__ == "__main__":
    main()
