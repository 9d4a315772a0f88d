"""The ``sawtooth-twin`` command line."""
from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace

import numpy as np
from tqdm import tqdm

from . import demo
from .errors import SceneError, SimulationUnstable
from .engine.geometry import FACES
from .resources import find_scene
from .engine.scene import Scene
from .engine.simulator import Simulator


def _simulate(args: argparse.Namespace) -> int:
    scene = Scene.from_yaml(find_scene(args.scene))
    if args.method or args.dt:
        integ = replace(scene.integrator, **{k: v for k, v in
                                             (("method", args.method), ("dt", args.dt)) if v})
        scene = scene.with_changes(integrator=integ)
    t0 = time.perf_counter()
    sim = Simulator(scene)
    sim.run(0.0)
    setup = time.perf_counter() - t0
    steps = round(args.duration / scene.integrator.dt)
    t0 = time.perf_counter()
    with tqdm(total=steps, unit="step", unit_scale=True, disable=args.quiet, mininterval=1.0,
              desc=f"{args.scene} ({sim.scene.particles.count} spheres)") as bar:
        sim.run(args.duration, progress=bar.update)
    wall = time.perf_counter() - t0
    warmup = min(args.warmup, 0.5 * args.duration)
    drift = sim.drift_velocity(since=warmup)
    gamma, faces = sim.post_collision_angles(since=warmup, by_face=True)
    contacts = sim.mean_contact_duration(since=warmup)
    n = sim.scene.particles.count
    geom = sim.geometry
    print(f"scene               {find_scene(args.scene)}")
    print(f"spheres             {n}" + (f" ({n / geom.capacity:.3f} of the maximum "
                                         f"{geom.max_per_cell} per cell)" if geom else ""))
    print(f"simulated           {sim.time:.4g} s with {scene.integrator.method}, "
          f"dt = {scene.integrator.dt:.3g} s (observables after {warmup:.3g} s)")
    print(f"drift velocity v_y  {drift.mean * 1e3:.4g} +- {drift.stderr * 1e3:.2g} mm/s "
          f"(negative: towards -y, the paper's direction)")
    if len(gamma):
        print(f"wall collisions     {len(gamma)}, {100 * np.mean(gamma > 90):.1f} % leave with "
              f"gamma > 90 deg")
        split = []
        for face in FACES:
            on = faces == face
            if on.any():
                split.append(f"{face} {on.sum()} ({100 * np.mean(gamma[on] > 90):.0f} %)")
        print(f"  by face ended on  {', '.join(split)} (share above 90 deg in brackets)")
    if contacts.n:
        print(f"contact duration    {contacts.mean * 1e3:.4g} +- {contacts.stderr * 1e3:.2g} ms "
              f"(mean of {contacts.n})")
    print(f"run speed           {wall:.3g} s wall for {sim.time:.4g} s simulated: "
          f"{sim.time / wall:.3g} x real time, {n * steps / wall:.3g} particle-steps/s "
          f"(set-up and compile {setup:.3g} s)")
    return 0


def _add_replay(sub) -> None:
    """The ``replay`` subcommand: a recorded MCAP -> rerun (imports rerun only when run)."""

    def run(args: argparse.Namespace) -> int:
        from .viz.replay import ReplayError, replay

        try:
            s = replay(args.mcap, rrd=args.rrd, spawn=args.spawn, velocities=args.velocities,
                       namespace=args.namespace, radius=args.radius, progress=not args.quiet)
        except ReplayError as exc:
            print(f"sawtooth-twin replay: {exc}", file=sys.stderr)
            return 2
        print(f"replayed {s.frames} frames, {s.t_start:.6g} s to {s.t_end:.6g} s simulated"
              f"{f' (namespace {s.namespace})' if s.namespace else ''}"
              f"{' (recovered: the file has no summary)' if s.recovered else ''}")
        print(f"entities  {', '.join(s.entities)}")
        if s.rrd is not None:
            print(f"written   {s.rrd}")
        return 0

    rep = sub.add_parser("replay", help="log a recorded MCAP to rerun (.rrd file or viewer)")
    rep.add_argument("mcap", help="MCAP file recorded by the twin node; a file cut short "
                                  "(e.g. the recorder was killed) replays its complete "
                                  "chunks, with a warning")
    rep.add_argument("--rrd", help="write the rerun recording to this file "
                                   "(default without --spawn: the MCAP's name with .rrd)")
    rep.add_argument("--spawn", action="store_true", help="open a rerun viewer and stream to it")
    rep.add_argument("--velocities", action="store_true", help="add velocity arrows")
    rep.add_argument("--namespace", help="which twin, when the file holds several")
    rep.add_argument("--radius", type=float,
                     help="sphere radius [m] (default: from the recording's metadata)")
    rep.add_argument("--quiet", action="store_true", help="no progress bar")
    rep.set_defaults(func=run)


def _add_sweep(sub) -> None:
    """The ``sweep`` subcommand: a grid of scenes on Dask into a resumable CSV (imports Dask
    only when run)."""

    def run(args: argparse.Namespace) -> int:
        from .studies.sweep import command

        if args.fast and (args.method is not None or args.dt is not None):
            swp.error("--fast sets both the integrator and dt; give either --fast or "
                      "--method/--dt")
        return command(args)

    swp = sub.add_parser("sweep", help="run a grid of scenes on Dask into one CSV (resumes)")
    swp.add_argument("spec", help="sweep spec (YAML), or the name of one in config/sweeps")
    swp.add_argument("--out", help="CSV to write, or to resume (default: <spec name>.csv here)")
    where = swp.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                       help="run on this existing Dask scheduler's workers")
    where.add_argument("--workers", type=int,
                       help="local worker processes (default: one per core)")
    swp.add_argument("--method", choices=("gear5", "verlet"),
                     help="override every run's integrator")
    swp.add_argument("--dt", type=float, help="override every run's time step [s]")
    swp.add_argument("--fast", action="store_true",
                     help="use the cheapest integrator and dt that keep the standard scene's "
                          "drift within 2 %% of the reference (docs/accuracy; not with "
                          "--method/--dt)")
    swp.add_argument("--quiet", action="store_true", help="no progress bar")
    swp.set_defaults(func=run)


def _add_figures(sub) -> None:
    """The ``figures`` subcommand: the paper's figures from the sweep CSVs (runs nothing)."""

    def run(args: argparse.Namespace) -> int:
        from .studies.paper import command

        return command(args)

    fig = sub.add_parser("figures", help="draw the paper's figures from the sweep CSVs "
                                         "(config/sweeps/fig*.yaml) and write summary.md")
    fig.add_argument("--data", default="docs/reproduction",
                     help="folder with <spec>.csv (default: docs/reproduction)")
    fig.add_argument("--out", help="folder for the PNGs and summary.md (default: --data)")
    from .studies.paper import FIGURES

    fig.add_argument("--only", nargs="+", metavar="FIGURE",
                     help=f"only these: {' '.join(FIGURES)}")
    fig.set_defaults(func=run)


def _add_contacts(sub) -> None:
    """The ``contacts`` subcommand: e(v) and contact durations of a scene's contact laws."""

    def run(args: argparse.Namespace) -> int:
        from .studies.contacts import command

        return command(args)

    con = sub.add_parser("contacts", help="tabulate e and the contact duration of a head-on "
                                          "collision at 0.02-1 m/s for the scene's contacts")
    con.add_argument("scene", help="scene file, or the name of one in config/scenes")
    con.add_argument("--png", help="also plot e(v) and the duration against v to this PNG")
    con.set_defaults(func=run)


def _add_stability(sub) -> None:
    """The ``stability`` subcommand: the table of hard cases, each in a guarded process."""

    def run(args: argparse.Namespace) -> int:
        from .studies.stability import command

        return command(args)

    stb = sub.add_parser("stability", help="run the hard cases and write the stability report")
    stb.add_argument("--out", default="docs/stability",
                     help="folder for stability.md and stability.csv (default: docs/stability)")
    stb.add_argument("--timeout", type=float, default=300.0,
                     help="wall seconds before a case counts as a hang and is killed (300)")
    stb.add_argument("--only", nargs="+", metavar="CASE", help="run only these cases")
    stb.add_argument("--quiet", action="store_true", help="no progress bar")
    stb.set_defaults(func=run)


def _add_accuracy(sub) -> None:
    """The ``accuracy`` subcommand: error against run time of each integrator (imports the
    study, Dask and matplotlib only when run)."""

    def run(args: argparse.Namespace) -> int:
        from .studies.accuracy import command

        return command(args)

    acc = sub.add_parser("accuracy", help="measure each integrator's error against its run "
                                          "time and write the accuracy report")
    acc.add_argument("--out", default="docs/accuracy",
                     help="folder for accuracy.md, accuracy.csv and work_precision.png "
                          "(default: docs/accuracy)")
    acc.add_argument("--only", nargs="+", choices=("a", "b", "c"),
                     help="run only these studies: a (single collisions), b (trajectory), "
                          "c (drift speed)")
    acc.add_argument("--workers", type=int,
                     help="local Dask worker processes (default: one per core; 0: run in "
                          "this process)")
    acc.add_argument("--seeds", type=int, default=10, help="seeds per dt in study c (10)")
    acc.add_argument("--duration", type=float, default=17.0,
                     help="simulated seconds per run in study c, warm-up included (17)")
    acc.add_argument("--warmup", type=float, default=2.0,
                     help="seconds left out of study c's drift (2)")
    acc.add_argument("--quiet", action="store_true", help="no progress bar")
    acc.set_defaults(func=run)


def _add_node(sub) -> None:
    """``node`` and ``commander``: the ROS 2 nodes (arguments after them go to ROS, e.g.
    ``--ros-args -p scene:=standard``); ``verify``: reproduce a recording offline;
    ``recover``: a recording cut short made complete."""

    def node(args: argparse.Namespace) -> int:
        from .ros.node import main as node_main
        return node_main([sys.argv[0], *args.ros_args])

    def commander(args: argparse.Namespace) -> int:
        from .ros.commander import main as commander_main
        return commander_main([sys.argv[0], *args.ros_args])

    def verify(args: argparse.Namespace) -> int:
        from .recording.reader import RecordingError
        from .recording.verify import reproduce
        try:
            c = reproduce(args.mcap)
        except RecordingError as exc:
            print(f"sawtooth-twin verify: {exc}", file=sys.stderr)
            return 2
        print(f"{c.frames} frames, {c.commands} commands ({c.rejected} refused again): largest "
              f"position difference {c.max_difference:.3g} m"
              + (" (recovered: the file has no summary)" if c.recovered else ""))
        return 0 if c.frames and c.max_difference == 0.0 else 1

    def recover(args: argparse.Namespace) -> int:
        from .recording.reader import RecordingError
        from .recording.recover import recover as run_recover
        try:
            r = run_recover(args.mcap, out=args.out, overwrite=args.overwrite)
        except RecordingError as exc:
            print(f"sawtooth-twin recover: {exc}", file=sys.stderr)
            return 2
        if r.warning:
            print(r.warning, file=sys.stderr)
        print(f"{'recovered' if r.was_cut else 'copied (the file was complete)'} {r.messages} "
              f"messages on {r.topics} topics, up to t = {r.t_end:.6g} s, into {r.out}")
        return 0

    for name, func, text in (("node", node, "run the twin node (twin_node)"),
                             ("commander", commander, "run a shaker_commander node")):
        p = sub.add_parser(name, help=text, add_help=False)
        p.add_argument("ros_args", nargs=argparse.REMAINDER)
        p.set_defaults(func=func)
    v = sub.add_parser("verify", help="replay a recording through the engine and compare the "
                                      "poses (exit 0 when identical)")
    v.add_argument("mcap", help="MCAP file recorded by the twin node (one cut short is "
                                "compared as far as its complete chunks go, with a warning)")
    v.set_defaults(func=verify)
    r = sub.add_parser("recover", help="rewrite a recording cut short (e.g. by SIGKILL) as a "
                                       "complete, indexed MCAP of its complete chunks")
    r.add_argument("mcap", help="MCAP file recorded by the twin node")
    r.add_argument("--out", help="file to write (default: RUN.recovered.mcap beside RUN.mcap)")
    r.add_argument("--overwrite", action="store_true", help="replace an existing --out file")
    r.set_defaults(func=recover)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sawtooth-twin",
                                     description="Digital twin of a shaken sawtooth channel.")
    sub = parser.add_subparsers(dest="command", required=True)
    sim = sub.add_parser("simulate", help="run a scene and print its observables")
    sim.add_argument("--scene", default="standard",
                     help="scene file, or the name of one in config/scenes (default: standard)")
    sim.add_argument("--duration", type=float, default=20.0, help="simulated seconds (20)")
    sim.add_argument("--warmup", type=float, default=2.0,
                     help="seconds left out of the observables (2, at most half the run)")
    sim.add_argument("--method", choices=("gear5", "verlet"), help="override the integrator")
    sim.add_argument("--dt", type=float, help="override the time step [s]")
    sim.add_argument("--quiet", action="store_true", help="no progress bar")
    sim.set_defaults(func=_simulate)
    _add_replay(sub)
    _add_sweep(sub)
    _add_figures(sub)
    _add_contacts(sub)
    _add_stability(sub)
    _add_accuracy(sub)
    _add_node(sub)
    demo.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (SceneError, SimulationUnstable) as exc:
        print(f"sawtooth-twin: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
