# SPDX-License-Identifier: MIT
"""This tree's engine against another git revision's, side by side in one process.

Usage (from the repository root):
    .venv/bin/python bench/versus.py --base REV [--case workload|standard]
                                     [--sizes 500 2000 10000] [--methods gear5 verlet]
                                     [--repeats 9]

The base revision's ``sawtooth_twin/`` is exported (``git archive``) into a temporary folder
under another package name and imported beside this tree's package (the package imports itself
only relatively). For each method and size, one simulator of each package runs the same scene
from the same seed, warmed 0.2 s, and their runs alternate (``bench/ab.py``), each of about
``--particle-steps`` particle-steps; both compile into a fresh numba cache (about 30 s a
kernel). Prints base / this tree per line (above 1: this tree is faster). Cases:
``workload``, the bench-lammps scene at each size (``bench/lammps/workload.py``);
``standard``, the standard scene (126 spheres; ``--sizes`` is ignored).

Two compilations of the same code run measurably apart (a compiled kernel's speed carries a
layout component), so run the tool once with ``--base HEAD`` on a clean tree (A against A)
to see the spread before reading a difference as a gain. Writes nothing.
"""
from __future__ import annotations

import argparse
import dataclasses
import importlib
import io
import os
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
# Both packages compile into one fresh cache: each would point numba's one cache folder at its
# own (kernels/jit.py), and the last import would win for both.
TMP = tempfile.TemporaryDirectory()
os.environ["NUMBA_CACHE_DIR"] = str(Path(TMP.name) / "numba")

import sawtooth_twin  # noqa: E402
from bench.ab import alternate, ratio  # noqa: E402
from bench.cpu import cpu_model  # noqa: E402
from bench.lammps.workload import Workload  # noqa: E402
from sawtooth_twin.resources import find_scene  # noqa: E402

BASE_NAME = "sawtooth_twin_base"
# Revisions before the kernels had a cache of their own patched numba's save with a lock, once
# per process; a second copy of the package would lock the same index file again inside the
# first lock and wait forever. (Today's kernels/jit.py patches nothing: no copy needs this.)
LOCK_PATCH = "IndexDataCacheFile.save = _locked_save"


def import_revision(rev: str, into: Path) -> ModuleType:
    """Import revision ``rev``'s package as BASE_NAME from a copy under ``into``."""
    tar = subprocess.run(["git", "archive", rev, "sawtooth_twin"], cwd=ROOT, check=True,
                         capture_output=True).stdout
    with tarfile.open(fileobj=io.BytesIO(tar)) as t:
        t.extractall(into, filter="data")
    (into / "sawtooth_twin").rename(into / BASE_NAME)
    jit = into / BASE_NAME / "engine" / "kernels" / "jit.py"
    jit.write_text(jit.read_text().replace(LOCK_PATCH, "pass  # patched by this tree's copy"))
    sys.path.insert(0, str(into))
    return importlib.import_module(BASE_NAME)


def simulator(pkg: ModuleType, case: str, method: str, count: int | None) -> object:
    """A warmed simulator of ``pkg`` for the case."""
    if case == "workload":
        scene = pkg.Scene.from_dict(Workload(count=count).scene_dict(method))
    else:
        # this tree's file: a revision's copy is not installed, so it finds no named scene
        scene = pkg.Scene.from_yaml(find_scene("standard"))
        scene = scene.with_changes(
            integrator=dataclasses.replace(scene.integrator, method=method))
    sim = pkg.Simulator(scene)
    sim.run(0.2)
    return sim


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", required=True, help="the git revision to compare with")
    ap.add_argument("--case", choices=["workload", "standard"], default="workload")
    ap.add_argument("--sizes", type=int, nargs="+", default=[500, 2000, 10000])
    ap.add_argument("--methods", nargs="+", choices=["gear5", "verlet"],
                    default=["gear5", "verlet"])
    ap.add_argument("--repeats", type=int, default=9)
    ap.add_argument("--particle-steps", type=float, default=1e7)
    args = ap.parse_args()
    print(f"CPU: {cpu_model()}; base {args.base} against this tree", flush=True)
    sizes = args.sizes if args.case == "workload" else [None]
    with TMP as tmp:
        base = import_revision(args.base, Path(tmp))
        for method in args.methods:
            for count in sizes:
                sims = {"this": simulator(sawtooth_twin, args.case, method, count),
                        "base": simulator(base, args.case, method, count)}
                n = len(sims["this"].tracers)
                out = alternate(sims, max(100, round(args.particle_steps / n)), args.repeats)
                print(f"  {method:6} {n:6} spheres: this tree {out['this']['median']:6.2f}, "
                      f"base {out['base']['median']:6.2f} ns per particle-step, base / this "
                      f"{ratio(out['this'], out['base']):.3f} (CPU time "
                      f"{ratio(out['this'], out['base'], 'cpu_runs'):.3f})", flush=True)


if __name__ == "__main__":
    main()
