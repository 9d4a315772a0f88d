# SPDX-License-Identifier: MIT
"""What publishing costs: the twin node at 30 Hz of simulated time against the bare engine.

Usage (from the repository root):
    .venv/bin/python bench/node_overhead.py [--seconds S] [--repeats K] [--rate HZ]
        [--pace SECONDS]

Four variants advance the same standard scene by the same frames, alternating, K repeats:
medians of the wall time per simulated second, and the cost over the engine as the median of
the repeats' ratios (each repeat runs every variant back to back, so a host whose speed drifts
between repeats, as this shared one does, moves both sides of a ratio alike):
  engine     Twin.advance(): Simulator.run_steps over the frame's steps, nothing else;
  node       TwinNode.step_frame(): the frame's arrays, the drift window, and publishing
             PoseArray, PointCloud2, Float64, /clock (and /diagnostics once a second);
  node+mcap  the same with the recording on;
  node+rerun the same streaming live to a rerun server started here (headless, saving to a
             temporary .rrd: it runs on this machine's cores, as a viewer beside the twin
             would), the stream's worker thread included.
No executor spins: the node thread does exactly the work of a frame.

Then (``--pace``, default 20 s; 0 to skip) the twin keeping pace: ``twin_node`` started as a
program at real_time_factor 1.0 with the standard scene for that many simulated seconds, while
this process reads its /diagnostics: the achieved real-time factor of each second, the largest
lateness of a frame against its wall-clock schedule [publish periods] and the count of frames
more than one period late. Writes docs/benchmarks/node_overhead.{md,json}.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", str(150 + os.getpid() % 50))

import rclpy  # noqa: E402
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402

from bench.cpu import cpu_model  # noqa: E402
from msg_adapters import diagnostic_statuses  # noqa: E402
from sawtooth_twin.ros.node import TwinNode  # noqa: E402
from sawtooth_twin.viz.server import serve  # noqa: E402

OUT = ROOT / "docs" / "benchmarks"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=1.0, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--rate", type=float, default=30.0, help="publish rate [Hz]")
    ap.add_argument("--pace", type=float, default=20.0,
                    help="simulated seconds of the paced twin_node run (0: skip it)")
    args = ap.parse_args()
    cpu = cpu_model()
    print(f"CPU: {cpu}", flush=True)
    rclpy.init()
    tmp = tempfile.TemporaryDirectory()
    stack = contextlib.ExitStack()
    server = stack.enter_context(serve(Path(tmp.name) / "live.rrd"))
    common = [Parameter("real_time_factor", value=0.0), Parameter("publish_rate", value=args.rate)]
    nodes = {"node": TwinNode("bench_plain", parameter_overrides=common),
             "node+mcap": TwinNode("bench_rec", parameter_overrides=common + [
                 Parameter("record", value=f"{tmp.name}/bench.mcap")]),
             "node+rerun": TwinNode("bench_live", parameter_overrides=common + [
                 Parameter("rerun", value=server.url)])}
    engine = TwinNode("bench_engine", parameter_overrides=common).twin  # same state, no node
    frames = round(args.seconds * args.rate)

    def run_engine() -> None:
        for _ in range(frames):
            engine.advance()

    def run_node(node: TwinNode):
        def run() -> None:
            for _ in range(frames):
                node.step_frame()
        return run

    variants = {"engine": run_engine, **{k: run_node(n) for k, n in nodes.items()}}
    for run in variants.values():
        run()  # warm up: leave the lattice start
    times = {k: [] for k in variants}
    for r in range(args.repeats):
        for name, run in variants.items():
            t0 = time.perf_counter()
            run()
            times[name].append((time.perf_counter() - t0) / args.seconds)
        print(f"repeat {r + 1}/{args.repeats}: " + ", ".join(
            f"{k} {v[-1]:.3f} s/s" for k, v in times.items()), flush=True)
    med = {k: statistics.median(v) for k, v in times.items()}
    rows = [{"variant": k, "wall_per_simulated_s": v, "real_time_factor": 1 / v,
             "overhead_vs_engine": statistics.median(
                 a / b for a, b in zip(times[k], times["engine"])) - 1,
             "overhead_vs_node": statistics.median(
                 a / b for a, b in zip(times[k], times["node"])) - 1}
            for k, v in med.items()]
    command = " ".join([".venv/bin/python", "bench/node_overhead.py", *sys.argv[1:]])
    lines = [f"`{command}` on {cpu}, {time.strftime('%Y-%m-%d')}.", "",
             f"Publishing at {args.rate:g} Hz of simulated time, standard scene (126 spheres, "
             f"gear5), medians of {args.repeats} alternating runs of {args.seconds:g} s (the "
             "cost: the median of the repeats' ratios):",
             "", "| variant | wall s per simulated s | x real time | cost over the engine | "
             "over the node |", "|---|---|---|---|---|"]
    lines += [f"| {r['variant']} | {r['wall_per_simulated_s']:.3f} | "
              f"{r['real_time_factor']:.2f} | {100 * r['overhead_vs_engine']:+.1f} % | "
              f"{100 * r['overhead_vs_node']:+.1f} % |" for r in rows]
    stream = nodes["node+rerun"].live
    for n in nodes.values():
        n.destroy_node()   # the live stream sends what it holds, then closes
    stack.close()
    live = stream.counts()
    lines += ["", f"The live stream sent {live.frames_sent} frames and dropped "
              f"{live.frames_dropped} (queue full, or the viewer not taking them)."]
    result = {"cpu": cpu, "command": command, "overhead": rows,
              "live_frames": {"sent": live.frames_sent, "dropped": live.frames_dropped}}
    if args.pace > 0:
        result["pace"] = pace = paced_run(args.pace, args.rate)
        lines += ["", f"Keeping pace: `twin_node` at real_time_factor 1.0, {args.rate:g} Hz, the "
                  f"standard scene for {args.pace:g} simulated s, its /diagnostics read by this "
                  "process (one report per simulated second):", "",
                  "| reports | real-time factor: median (min-max) | largest frame lateness "
                  "[publish periods] | frames > 1 period late |", "|---|---|---|---|",
                  f"| {len(pace['rtf'])} | {statistics.median(pace['rtf']):.3f} "
                  f"({min(pace['rtf']):.3f}-{max(pace['rtf']):.3f}) | "
                  f"{max(pace['lateness']):.2f} | {pace['late_frames']} |"]
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "node_overhead.md").write_text("\n".join(lines) + "\n")
    (OUT / "node_overhead.json").write_text(json.dumps(result, indent=1))
    print("\n".join(lines))
    rclpy.try_shutdown()


def paced_run(seconds: float, rate: float) -> dict:
    """Run twin_node at real time for ``seconds`` simulated seconds and collect its pace
    diagnostics: rtf (per report), lateness (largest per report) and late_frames (total)."""
    got: list[dict] = []
    probe = rclpy.create_node("pace_probe")
    probe.create_subscription(DiagnosticArray, "/diagnostics",
                              lambda m: got.extend(s.values for s in diagnostic_statuses(m)), 50)
    proc = subprocess.Popen(
        [sys.executable, "-m", "sawtooth_twin.ros.node", "--ros-args", "-p", "real_time_factor:=1.0",
         "-p", f"publish_rate:={rate}", "-p", f"duration:={seconds}"], cwd=ROOT,
        stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    try:
        while proc.poll() is None:
            rclpy.spin_once(probe, timeout_sec=0.1)
        for _ in range(10):  # the last reports
            rclpy.spin_once(probe, timeout_sec=0.05)
    finally:
        if proc.poll() is None:
            proc.kill()
        probe.destroy_node()
    if proc.returncode != 0:
        raise SystemExit(f"twin_node exited with {proc.returncode}")
    paced = [v for v in got if "real_time_factor" in v and "late_frames" in v]
    if not paced:
        raise SystemExit("no pace diagnostics received from twin_node")
    return {"rtf": [float(v["real_time_factor"]) for v in paced],
            "lateness": [float(v["frame_lateness_max_periods"]) for v in paced],
            "late_frames": int(paced[-1]["late_frames"])}


if __name__ == "__main__":
    main()
