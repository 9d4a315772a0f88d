# SPDX-License-Identifier: MIT
"""What the accuracy study runs: its setups, the single collisions of study a, the dense run of
study b, the drift runs of study c, each as a task with ``run() -> dict`` (a Dask worker runs
it)."""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np

from ...engine.contact_reference import hertz_collision, undamped_hertz_duration
from ...engine.geometry import channel_geometry
from ...engine.integrators import METHODS
from ...engine.limits import max_stable_dt
from ...engine.scene import Scene
from ...engine.simulator import Simulator, initial_positions
from ..protocol import run_one
from ..spec import RunLength, RunTask, apply_changes, run_id, scene_data

STUDIES = ("a", "b", "c")
TOLERANCE = 0.02          # the drift criterion: 2 % of the reference
RESOLVED_SIGMAS = 2.0     # a difference is resolved beyond this many standard errors
MIN_DT = 1e-6             # [s] the smallest dt of studies a and b
N_DTS = 12                # dts per integrator in studies a and b

COLLISION_SPEEDS = (0.05, 0.2, 0.5)   # [m/s] the standard scene's impacts reach ~0.5 m/s
COLLISION_KINDS = ("sphere-sphere", "sphere-wall")
COLLISION_GAP = 1e-4                  # [m] start this far from contact


@dataclass(frozen=True)
class TrajectorySetup:
    """Study b: ``count`` spheres in ``cells`` cells of the standard channel, velocities
    uniform in a disc of radius ``speed`` [m/s] and rolling, run ``duration`` [s], compared at
    ``checkpoints`` evenly spaced times with gear5 at ``reference_dt`` [s] (its uncertainty:
    the distance to gear5 at ``check_dt``)."""
    count: int = 30
    cells: int = 2
    speed: float = 0.2
    duration: float = 0.05
    checkpoints: int = 10
    reference_dt: float = 1e-7
    check_dt: float = 2e-7
    seed: int = 0


@dataclass(frozen=True)
class DriftSetup:
    """Study c: ``seeds`` seeds per setting, each run ``duration`` [s] of which ``warmup`` [s]
    are left out; the reference is ``reference`` (method, dt)."""
    seeds: int = 10
    duration: float = 17.0
    warmup: float = 2.0
    reference: tuple = ("gear5", 2.5e-6)


TRAJECTORY = TrajectorySetup()
DRIFT = DriftSetup()


# ----------------------------------------------------------------------------- helpers

def standard_scene() -> dict:
    """``config/scenes/standard.yaml`` as a plain dict."""
    return scene_data("standard")


def with_integrator(scene: Mapping[str, Any], method: str, dt: float) -> dict:
    """A copy of the scene dict with integrator ``method`` at ``dt`` [s]."""
    return apply_changes(scene, {"integrator.method": method, "integrator.dt": float(dt)})


def scene_limit(scene: Mapping[str, Any], method: str) -> float:
    """The largest dt [s] ``check_scene`` accepts for ``scene`` with ``method``."""
    return max_stable_dt(Scene.from_dict(with_integrator(scene, method, 1e-6)))


def round_down(x: float, digits: int = 3) -> float:
    """x rounded down to ``digits`` significant digits (a dt that stays within a limit)."""
    scale = 10.0 ** (math.floor(math.log10(x)) - digits + 1)
    return math.floor(x / scale * (1 + 1e-12)) * scale


def dt_range(top: float, n: int = N_DTS, bottom: float = MIN_DT) -> list[float]:
    """n dts [s] evenly spaced in log from ``bottom`` to ``top`` (3 significant digits, the
    top one rounded down so that it stays accepted)."""
    if not (0 < bottom < top):
        raise ValueError(f"dt range {bottom:g} to {top:g} s; need 0 < bottom < top")
    out = [float(f"{x:.3g}") for x in np.geomspace(bottom, top, n)[:-1]]
    return sorted(set(out + [round_down(top)]))


def fmt_dt(dt: float) -> str:
    """A time step [s] as text (3 significant digits)."""
    return f"{dt:.3g}"


# ----------------------------------------------------------------------------- a: collisions

@dataclass(frozen=True)
class CollisionCase:
    """One head-on collision: ``scene`` (dict without integrator), run ``duration`` [s];
    the contact law's k_n [N/m], gamma_n [1/s], m_eff [kg] and d [m] for the reference."""
    kind: str
    speed: float
    scene: dict = field(compare=False)
    duration: float
    k_n: float
    gamma_n: float
    m_eff: float
    d: float

    @property
    def label(self) -> str:
        """Shown beside the progress bar."""
        return f"{self.kind} at {self.speed:g} m/s"

    def reference(self) -> tuple[float, float]:
        """(restitution, contact duration [s]) from the scipy reference."""
        return hertz_collision(self.speed, k_n=self.k_n, gamma_n=self.gamma_n,
                               m_eff=self.m_eff, d=self.d)


def collision_cases(base: Mapping[str, Any] | None = None, *,
                    speeds: Sequence[float] = COLLISION_SPEEDS,
                    kinds: Sequence[str] = COLLISION_KINDS) -> tuple[CollisionCase, ...]:
    """The single collisions of study a, with the particles and contact laws of ``base``
    (default: the standard scene). speeds [m/s]: approach speeds."""
    base = standard_scene() if base is None else base
    laws = Scene.from_dict(base)  # gamma_n as the engine gets it (also when given by e)
    p = base["particles"]
    radius, density = float(p["radius"]), float(p["density"])
    d = 2.0 * radius
    mass = density * 4.0 / 3.0 * math.pi * radius ** 3
    out = []
    for kind in kinds:
        if kind not in COLLISION_KINDS:
            raise ValueError(f"collision kind {kind!r}; allowed: {', '.join(COLLISION_KINDS)}")
        for v in speeds:
            if not (v > 0 and math.isfinite(v)):
                raise ValueError(f"collision speed {v!r}; allowed: a finite speed > 0 m/s")
            if kind == "sphere-sphere":
                law, m_eff = base["contacts"]["particle"], mass / 2.0
                solved = laws.particle_contacts
                particles = {"positions": [[-radius - COLLISION_GAP, 0.0],
                                           [radius + COLLISION_GAP, 0.0]],
                             "velocities": [[v / 2, 0.0], [-v / 2, 0.0]]}
                scene = {"contacts": {"particle": dict(law)}}
                approach = 2 * COLLISION_GAP / v
            else:
                law, m_eff = base["contacts"]["wall"], mass
                solved = laws.wall_contacts
                width = 0.05
                particles = {"positions": [[width / 2 - radius - COLLISION_GAP, 0.05]],
                             "velocities": [[v, 0.0]]}
                scene = {"contacts": {"wall": dict(law)},
                         "channel": {"shape": "straight", "width": width, "length": 0.1}}
                approach = COLLISION_GAP / v
            k_n, gamma_n = solved.k_n, solved.gamma_n
            scene = {"seed": 0, "particles": {"radius": radius, "density": density,
                                              **particles}, **scene}
            # long enough for the contact to end: damping only shortens it
            duration = approach + 4 * undamped_hertz_duration(v, k_n=k_n, m_eff=m_eff, d=d)
            out.append(CollisionCase(kind, float(v), scene, duration, k_n, gamma_n, m_eff, d))
    return tuple(out)


def collision_limit(cases: Sequence[CollisionCase], method: str) -> float:
    """The largest dt [s] the check accepts for every case."""
    return min(scene_limit(c.scene, method) for c in cases)


@dataclass(frozen=True)
class CollisionTask:
    """Every collision case at one (method, dt), timed as the best of ``repeats``."""
    method: str
    dt: float
    cases: tuple
    repeats: int = 3

    study = "a"

    @property
    def label(self) -> str:
        """Shown beside the progress bar."""
        return f"a {self.method} {fmt_dt(self.dt)}"

    def cost(self) -> float:
        """Particle-steps this task plans (its share of the progress bar)."""
        return sum(len(c.scene["particles"]["positions"]) * c.duration / self.dt
                   for c in self.cases)

    def run(self) -> dict:
        """{"restitution": [...], "duration": [s, ...] per case, "wall": s, "steps": n}."""
        best, e, tc, steps = math.inf, [], [], 0
        for rep in range(max(1, self.repeats)):
            wall, e, tc, steps = 0.0, [], [], 0
            for case in self.cases:
                sim = Simulator(Scene.from_dict(with_integrator(case.scene, self.method,
                                                                 self.dt)))
                t0 = time.perf_counter()
                sim.run(case.duration)
                wall += time.perf_counter() - t0
                steps += sim.step_count
                if case.kind == "sphere-sphere":
                    durations = sim.contact_durations()
                    vel = sim.velocities
                    e.append((vel[1, 0] - vel[0, 0]) / case.speed)
                else:
                    durations = sim.wall_contact_durations()
                    e.append(-sim.velocities[0, 0] / case.speed)
                # exactly one finished contact, or the measurement means nothing
                tc.append(float(durations[0]) if len(durations) == 1 else math.nan)
            best = min(best, wall)
        return {"restitution": e, "duration": tc, "wall": best, "steps": steps}


# ----------------------------------------------------------------------------- b: trajectories

def trajectory_scene(setup: TrajectorySetup = TRAJECTORY,
                     base: Mapping[str, Any] | None = None) -> dict:
    """Study b's scene (without integrator): the standard scene cut to ``setup.cells`` cells
    with ``setup.count`` spheres at sites of the dense packing, velocities drawn uniformly in a
    disc of radius ``setup.speed`` and spins that make them roll (no slip)."""
    base = standard_scene() if base is None else base
    data = apply_changes(base, {"channel.cells": setup.cells, "particles.fill": None,
                                "particles.tracer_fraction": None,
                                "particles.count": setup.count, "seed": setup.seed})
    scene = Scene.from_dict(data)
    rng = np.random.default_rng(setup.seed)
    geom = channel_geometry(scene.channel, scene.particles.radius)
    pos = initial_positions(scene, geom, rng)
    r = setup.speed * np.sqrt(rng.uniform(size=setup.count))
    phi = rng.uniform(0.0, 2.0 * math.pi, setup.count)
    vel = np.stack([r * np.cos(phi), r * np.sin(phi)], axis=1)
    radius = scene.particles.radius
    spin = np.stack([-vel[:, 1] / radius, vel[:, 0] / radius], axis=1)  # rolling: v_w = 0
    data = apply_changes(data, {"particles.count": None, "particles.positions": pos.tolist(),
                                "particles.velocities": vel.tolist(),
                                "particles.spins": spin.tolist()})
    data.pop("integrator", None)
    return data


def checkpoint_dt(dt: float, setup: TrajectorySetup) -> float:
    """dt [s] shortened so that a whole number of steps ends at every checkpoint."""
    span = setup.duration / setup.checkpoints
    return span / math.ceil(span / dt * (1 - 1e-12))


@dataclass(frozen=True)
class TrajectoryTask:
    """One run of study b: unwrapped positions at every checkpoint."""
    method: str
    dt: float
    scene: dict = field(compare=False)
    setup: TrajectorySetup = TRAJECTORY
    role: str = "run"   # run, reference (gear5 at reference_dt), check (gear5 at check_dt)
    repeats: int = 1    # the run is deterministic: repeats only refine its wall time (best)

    study = "b"

    @property
    def label(self) -> str:
        """Shown beside the progress bar."""
        return f"b {self.method} {fmt_dt(self.dt)}"

    def cost(self) -> float:
        """Particle-steps this task plans (its share of the progress bar)."""
        return self.setup.count * self.setup.duration / self.dt

    def run(self) -> dict:
        """{"positions": (checkpoints, n, 2) [m], "wall": s, "steps": n}."""
        per = round(self.setup.duration / self.setup.checkpoints / self.dt)
        best = math.inf
        for _ in range(max(1, self.repeats)):
            sim = Simulator(Scene.from_dict(with_integrator(self.scene, self.method,
                                                             self.dt)))
            out, wall = [], 0.0
            for _ in range(self.setup.checkpoints):
                t0 = time.perf_counter()
                sim.run_steps(per)
                wall += time.perf_counter() - t0
                out.append(sim.unwrapped_positions)
            best = min(best, wall)
        return {"positions": np.array(out), "wall": best, "steps": sim.step_count}


# ----------------------------------------------------------------------------- c: drift speed

@dataclass(frozen=True)
class DriftTask:
    """One seed of study c at (method, dt): a sweep run (``protocol.run_one``); ``checked``
    False runs it with the up-front check off (``Simulator(check=False)``)."""
    method: str
    dt: float
    seed: int
    scene: dict = field(compare=False)
    duration: float
    warmup: float
    checked: bool = True

    study = "c"

    @property
    def label(self) -> str:
        """Shown beside the progress bar."""
        return f"c {self.method} {fmt_dt(self.dt)} seed {self.seed}"

    spheres: int = 1

    def cost(self) -> float:
        """Particle-steps this task plans (its share of the progress bar)."""
        return self.spheres * self.duration / self.dt

    def run(self) -> dict:
        """Run the task (in a Dask worker); its result."""
        scene = {**with_integrator(self.scene, self.method, self.dt), "seed": self.seed}
        length = RunLength(duration=self.duration, warmup=self.warmup)
        task = RunTask(run_id(scene, length), (("integrator.method", self.method),
                                               ("integrator.dt", self.dt)), self.seed, scene,
                       length)
        return run_one(task, check=self.checked)


def drift_dts(scene: Mapping[str, Any] | None = None) -> dict[str, list[float]]:
    """Study c's dts [s]: for gear5 the reference 2.5e-6, 5e-6, the paper's 1e-5 and the
    check's limit, for verlet 1e-5 to its limit; then 2x, 4x (and 8x for gear5) the limit."""
    scene = standard_scene() if scene is None else scene
    g, v = (round_down(scene_limit(scene, m)) for m in METHODS)
    return {"gear5": [2.5e-6, 5e-6, 1e-5, g, 2 * g, 4 * g, 8 * g],
            "verlet": [1e-5, 2.5e-5, 5e-5, 1e-4, 2e-4, v, 2 * v, 4 * v]}


