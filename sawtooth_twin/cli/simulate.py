# SPDX-License-Identifier: MIT
"""``sawtooth-twin simulate``: run a scene and print its observables and speed."""
from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace

from ..engine.integrators import METHODS


def add_parser(sub) -> None:
    """Register ``simulate``."""
    sim = sub.add_parser("simulate", help="run a scene and print its observables")
    sim.add_argument("--scene", default="standard",
                     help="scene file, or the name of one in config/scenes (default: standard)")
    sim.add_argument("--duration", type=float, default=20.0, help="simulated seconds (20)")
    sim.add_argument("--warmup", type=float, default=2.0,
                     help="seconds left out of the observables (2, at most half the run)")
    sim.add_argument("--method", choices=METHODS, help="override the integrator")
    sim.add_argument("--dt", type=float, help="override the time step [s]")
    sim.add_argument("--quiet", action="store_true", help="no progress bar")
    sim.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Build the scene, run it with a progress bar, print what it measured."""
    # the engine (numba) loads only for the subcommands that run it
    import numpy as np
    from tqdm import tqdm

    from ..engine.geometry import FACES
    from ..engine.scene import Scene
    from ..engine.simulator import Simulator, compile_notice
    from ..resources import find_scene

    scene = Scene.from_yaml(find_scene(args.scene))
    if args.method or args.dt:
        integ = replace(scene.integrator, **{k: v for k, v in
                                             (("method", args.method), ("dt", args.dt)) if v})
        scene = scene.with_changes(integrator=integ)
    t0 = time.perf_counter()
    sim = Simulator(scene, on_compile=lambda s: print(compile_notice(s), file=sys.stderr,
                                                      flush=True))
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
