# SPDX-License-Identifier: MIT
"""A long run: the twin node for an hour of simulated time, recording, commanded every second.

Usage (from the repository root; tens of minutes of one core, so niced):
    nice -n 19 .venv/bin/python bench/soak.py [--seconds 3600] [--sample 10] [--keep]

``twin_node`` runs as a program with the standard scene at real_time_factor 0 (as fast as it
can), 30 frames per simulated second and ``record`` set; this process follows its /clock and
sends a shaker command at every whole simulated second (the frequency alternating between 5.0
and 5.5 Hz: a real change each time, which the twin applies and records), and every
``--sample`` wall seconds reads the node's resident memory (RSS, psutil) and the recording's
size. When the node has reached ``--seconds`` (it then closes the recording and exits), the
recording's summary gives the messages written, and ``sawtooth-twin verify`` re-runs it through
the engine (largest position difference: 0 m when the twin is deterministic over the hour).

Writes docs/benchmarks/soak.{md,json,csv,png}: RSS against simulated time (plot and a table
every ~5 simulated minutes), the recording's size, messages and commands, and verify's line. The
recording goes to a temporary folder, removed at the end unless ``--keep``.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", str(150 + os.getpid() % 50))

import psutil  # noqa: E402
import rclpy  # noqa: E402
from mcap.reader import make_reader  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402
from tqdm import tqdm  # noqa: E402

from bench.ab import command_line  # noqa: E402
from bench.cpu import cpu_model  # noqa: E402
from sawtooth_twin.ros.interface import TOPICS  # noqa: E402

OUT = ROOT / "docs" / "benchmarks"
FREQUENCIES = (5.0, 5.5)  # [Hz] the command alternates between them
MIB = 2 ** 20


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=3600.0, help="simulated seconds")
    ap.add_argument("--sample", type=float, default=10.0, help="wall seconds between samples")
    ap.add_argument("--keep", action="store_true", help="keep the recording (its path printed)")
    args = ap.parse_args()
    cpu = cpu_model()
    print(f"CPU: {cpu}; ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']}", flush=True)
    folder = Path(tempfile.mkdtemp(prefix="soak-"))
    mcap = folder / "soak.mcap"
    log = folder / "twin.log"
    started = time.monotonic()
    with open(log, "w") as out:
        twin = subprocess.Popen(
            [sys.executable, "-m", "sawtooth_twin.ros.node", "--ros-args",
             "-p", "real_time_factor:=0.0", "-p", f"duration:={args.seconds}",
             "-p", f"record:={mcap}"], cwd=ROOT, stdout=out, stderr=subprocess.STDOUT)
        samples, commands = run_commander(twin, mcap, args)
        status = twin.wait()
    wall = time.monotonic() - started
    if status != 0:
        raise SystemExit(f"twin_node exited with {status}; its log: {log}")
    with open(mcap, "rb") as f:
        summary = make_reader(f).get_summary()
    stats = summary.statistics
    recorded = sum(n for cid, n in stats.channel_message_counts.items()
                   if summary.channels[cid].topic == TOPICS["frequency"].under(""))
    size = mcap.stat().st_size
    print(f"recording: {size / MIB:.1f} MiB, {stats.message_count} messages; verifying ...",
          flush=True)
    t0 = time.monotonic()
    verify = subprocess.run([sys.executable, "-m", "sawtooth_twin.cli", "verify", str(mcap)],
                            cwd=ROOT, capture_output=True, text=True)
    verify_wall = time.monotonic() - t0
    result = {"cpu": cpu, "date": time.strftime("%Y-%m-%d"),
              "command": command_line(),
              "simulated_s": args.seconds, "wall_s": wall, "commands_sent": commands,
              "commands_recorded": recorded,
              "recording_bytes": size, "messages": stats.message_count,
              "messages_per_channel": {str(k): v for k, v in
                                       sorted(stats.channel_message_counts.items())},
              "chunks": stats.chunk_count, "verify_status": verify.returncode,
              "verify": (verify.stdout + verify.stderr).strip(), "verify_wall_s": verify_wall,
              "rss_mib": {"first": samples[0][2], "last": samples[-1][2],
                          "max": max(s[2] for s in samples)}}
    write(result, samples)
    if args.keep:
        print(f"kept: {mcap}")
    else:
        mcap.unlink()
        log.unlink(missing_ok=True)
        folder.rmdir()


def run_commander(twin: subprocess.Popen, mcap: Path, args
                  ) -> tuple[list[tuple[float, float, float, float]], int]:
    """Follow the twin's clock until it exits: a command at each whole simulated second, a
    sample (wall s, simulated s, RSS MiB, recording MiB) every ``args.sample`` wall seconds;
    the number of commands sent."""
    rclpy.init()
    node = rclpy.create_node("soak_commander")
    now = {"t": 0.0}
    node.create_subscription(Clock, TOPICS["clock"].name,
                             lambda m: now.update(t=m.clock.sec + m.clock.nanosec * 1e-9),
                             TOPICS["clock"].qos)
    pub = node.create_publisher(Float64, TOPICS["frequency"].under(""), TOPICS["frequency"].qos)
    proc = psutil.Process(twin.pid)
    samples, sent, last, next_sample = [], 0, 0, 0.0
    start = time.monotonic()
    bar = tqdm(total=round(args.seconds), unit="sim s", mininterval=5.0, desc="soak")
    while twin.poll() is None:
        rclpy.spin_once(node, timeout_sec=0.05)
        second = int(now["t"])
        if last < second < args.seconds:   # one command per whole simulated second
            pub.publish(Float64(data=FREQUENCIES[second % 2]))
            sent, last = sent + 1, second
        bar.update(second - bar.n)
        wall = time.monotonic() - start
        if wall >= next_sample:
            try:
                rss = proc.memory_info().rss / MIB
            except psutil.NoSuchProcess:
                break
            size = mcap.stat().st_size / MIB if mcap.exists() else 0.0
            samples.append((wall, now["t"], rss, size))
            bar.set_postfix(rss=f"{rss:.0f} MiB", file=f"{size:.0f} MiB")
            next_sample += args.sample
    bar.close()
    node.destroy_node()
    rclpy.try_shutdown()
    return samples, sent


def write(result: dict, samples: list[tuple[float, float, float, float]]) -> None:
    """soak.csv (every sample), soak.png, soak.json and soak.md."""
    import matplotlib  # plotting only here, at the end
    matplotlib.use("Agg")  # no display: a file
    import matplotlib.pyplot as plt  # (after the backend is chosen)

    OUT.mkdir(parents=True, exist_ok=True)
    with open(OUT / "soak.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["wall_s", "simulated_s", "rss_mib", "recording_mib"])
        w.writerows([f"{x:.3f}" for x in s] for s in samples)
    sim = [s[1] for s in samples]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(sim, [s[2] for s in samples], color="C0")
    ax.set_xlabel("simulated time [s]")
    ax.set_ylabel("twin_node resident memory (RSS) [MiB]", color="C0")
    ax.set_ylim(0, 1.2 * max(s[2] for s in samples))
    ax2 = ax.twinx()
    ax2.plot(sim, [s[3] for s in samples], color="C1")
    ax2.set_ylabel("recording size [MiB]", color="C1")
    ax.set_title(f"twin_node, {result['simulated_s']:g} simulated s at real_time_factor 0, "
                 "recording")
    fig.tight_layout()
    fig.savefig(OUT / "soak.png", dpi=110)
    (OUT / "soak.json").write_text(json.dumps(result, indent=1) + "\n")
    rows, step = [], 300.0    # a table row every ~5 simulated minutes
    for s in samples:
        if not rows or s[1] >= rows[-1][1] + step or s is samples[-1]:
            rows.append(s)
    rss = result["rss_mib"]
    lines = [f"`{result['command']}` on {result['cpu']}, {result['date']}.", "",
             f"`twin_node` with the standard scene (126 spheres, gear5, dt = 1e-5 s) at "
             f"real_time_factor 0 and 30 frames per simulated second for "
             f"{result['simulated_s']:g} simulated s, recording, a frequency command at every "
             f"simulated second ({result['commands_sent']} sent, "
             f"{result['commands_recorded']} received and recorded): "
             f"{result['wall_s'] / 60:.1f} min of wall time "
             f"({result['simulated_s'] / result['wall_s']:.2f}x real time, the machine shared).",
             "", "| what | figure |", "|---|---|",
             f"| resident memory (RSS): first sample / last / largest | {rss['first']:.1f} / "
             f"{rss['last']:.1f} / {rss['max']:.1f} MiB |",
             f"| recording | {result['recording_bytes'] / MIB:.1f} MiB, "
             f"{result['messages']} messages in {result['chunks']} chunks |",
             f"| `sawtooth-twin verify` (exit status {result['verify_status']}, "
             f"{result['verify_wall_s'] / 60:.1f} min) | {result['verify']} |",
             "", "RSS over the run (every sample: `soak.csv`; plot: `soak.png`):", "",
             "| wall [min] | simulated [s] | RSS [MiB] | recording [MiB] |", "|---|---|---|---|"]
    lines += [f"| {w / 60:.1f} | {t:.0f} | {r:.1f} | {m:.1f} |" for w, t, r, m in rows]
    (OUT / "soak.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
