# SPDX-License-Identifier: MIT
"""The Simulator: owns the state arrays, advances in chunks, runs the guards, fills observables."""
from __future__ import annotations

import importlib
import math
import time
from types import ModuleType
from typing import Callable

import numpy as np

from ..errors import SceneError, SimulationUnstable
from . import limits
from .geometry import ChannelGeometry, channel_geometry, wall_list_reach
from .integrators import INTEGRATORS
from .kernels.layout import (
    DONE,
    EVENTS_FULL,
    NEIGHBOURS_FULL,
    NO_DRIVE,
    NOT_FINITE,
    OVERLAP,
    RUNAWAY,
    STAGES,
    DriveTerms,
    EventBuffers,
    Params,
    WallArrays,
    WorkArrays,
    empty_cycles,
)
from .neighbours import SKIN_FRACTION, NeighbourList
from .observables import (
    Estimate,
    contact_durations,
    drift_velocity,
    mean_estimate,
    post_collision_angles,
)
from .ordering import RESORT_STEPS, SphereOrder
from .plan import Plan
from .scene import Drive, Scene, read_drive
from .state import State

_KERNELS: dict[Plan, Callable] = {}
CHUNK_STEPS = 20_000  # steps per kernel call: Python overhead and checkpoint copies are rare
SAMPLE_BUFFER = 256   # samples the kernel can write before Python drains them
MIN_PAIR_EVENTS = 1 << 16  # rows of the pair-event buffer at least (it also follows the list)
# Stands in for the walls of a channel-less scene: its kernel has no wall code to read it.
_NO_WALLS = WallArrays(*([np.zeros((0, 2))] * 3), np.zeros(0), *([np.zeros((0, 2))] * 3),
                       *([np.zeros(1, np.int64)] * 4), np.zeros(2))


def kernel_module(name: str) -> ModuleType:
    """The module ``kernels.<name>``, loaded on first use: importing the engine loads no numba
    kernel, and the kernels' process settings (``kernels.jit.configure``) are made here, once,
    before the first kernel is built."""
    from .kernels import jit  # the kernels load on first use: see above

    jit.configure()
    return importlib.import_module(f"{__package__}.kernels.{name}")


def compiled_kernel(plan: Plan) -> Callable:
    """The step kernel of ``plan``, compiled once per process (and cached on disk;
    ``kernels.step.make_step_kernel(plan, cache=False)`` builds one afresh)."""
    if plan not in _KERNELS:
        _KERNELS[plan] = kernel_module("step").make_step_kernel(plan)
    return _KERNELS[plan]


def compile_notice(seconds: float) -> str:
    """The line a program shows while the step kernel of a new scene shape compiles."""
    return (f"compiling the engine for this scene: first run on this machine, about "
            f"{seconds:.0f} s; cached afterwards")


def initial_positions(scene: Scene, geom: ChannelGeometry | None,
                      rng: np.random.Generator) -> np.ndarray:
    """(n, 2) [m]: the scene's explicit positions, or n sites drawn at random (without
    replacement) from the channel's dense packing, so any fill up to 1 places."""
    p = scene.particles
    if p.positions is not None:
        return p.positions.copy()
    sites = geom.all_sites()
    return sites[np.sort(rng.choice(len(sites), size=p.count, replace=False))]


def rolling_start(speed: float, radius: float,
                  angles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Velocities (n, 2) [m/s] of ``speed`` along ``angles`` [rad] and the spins (n, 2) [rad/s]
    that make them roll (contact point at rest: v_x = R w_y, v_y = -R w_x)."""
    vel = speed * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    return vel, np.stack([-vel[:, 1], vel[:, 0]], axis=1) / radius


def _permuted_copy(src: State, dst: State, permute: Callable) -> None:
    """dst's arrays := src's, the spheres reordered by ``permute(array, axis)`` (their axis:
    1 in the derivative stacks, else 0; the step counter as it is)."""
    for name, a in vars(src).items():
        getattr(dst, name)[...] = (a if name == "step" else
                                   permute(a, axis=1 if name in ("trans", "rot") else 0))


class Simulator:
    """Runs a :class:`Scene`.

    Public arrays are copies in the container frame: ``positions`` (n, 2) [m] wrapped into the
    periodic channel, ``unwrapped_positions`` (n, 2) [m], ``velocities`` (n, 2) [m/s], ``spins``
    (n, 2) [rad/s] (w_x, w_y). ``time`` [s]. ``tracers``: (n,) bool. All of them, ``state``,
    the contact events and the particle an error names are in the user's numbering (the
    scene's order), whatever order the kernel keeps the spheres in (``order``, a
    :class:`~.ordering.SphereOrder`); only ``neighbours`` and ``kernel_state`` are in the
    kernel's slots.

    Options (keyword only):

    - ``check``: refuse a scene whose dt cannot resolve its stiffest contact
      (``limits.check_scene``, also on :meth:`set_drive`); False runs it anyway, for studies
      of what happens past the limit (the run-time guards against NaN, deep overlap and
      runaway speed stay on).
    - ``observe``: record contact events (durations, post-collision angles);
      ``flush_subnormals``: run the kernel with subnormal numbers flushed to zero
      (``kernels/fpenv.py``; off only to measure what that saves); ``resort``: re-sort the
      spheres in memory by place now and then (``engine/ordering.py``; invisible to the user:
      every array, event and error names the spheres by the user's numbers; off to measure
      what it saves).
    - ``plan``: the kernel's compile-time shape, by default ``Plan.of(scene, observe=...,
      flush=...)``. A plan may leave out blocks the scene has (a benchmark's variant: the same
      scene with one term compiled out), never add one, and names the scene's integrator.
    - ``kernel``: the compiled step kernel to run, by default :func:`compiled_kernel` of the
      plan (shared in the process, cached on disk); e.g. ``make_step_kernel(plan, cache=False)``
      for one whose machine code can be inspected.
    - ``sample_interval`` [s] between the drift samples.
    - ``list_capacity``: the room of the pair and wall lists at start [entries] (default: from
      the sphere count, ``neighbours.INITIAL_*``); ``min_pair_events``: the least rows of the
      pair-event buffer (it also follows the list). Both grow as needed; small values only
      exercise the growth.
    - ``on_compile(seconds)``: called before the step kernel is compiled, with the seconds it
      is expected to take (the median of this machine's compiles so far); not called when the
      kernel is loaded from the disk cache or was built in this process. For programs that
      say why the first run of a scene shape waits.
    """

    def __init__(self, scene: Scene, *, check: bool = True, observe: bool = True,
                 flush_subnormals: bool = True, resort: bool = True,
                 plan: Plan | None = None,
                 kernel: Callable | None = None, sample_interval: float = 0.01,
                 list_capacity: int | None = None,
                 min_pair_events: int = MIN_PAIR_EVENTS,
                 on_compile: Callable[[float], None] | None = None) -> None:
        self.check = check
        if check:
            limits.check_scene(scene)
        self.scene = scene
        self.plan = (Plan.of(scene, observe=observe, flush=flush_subnormals, resort=resort)
                     if plan is None
                     else Plan.of(scene).variant(plan))
        self.geometry = (channel_geometry(scene.channel, scene.particles.radius)
                         if scene.channel is not None else None)
        p = scene.particles
        dt = scene.integrator.dt
        self.dt = dt
        n = p.count
        rng = np.random.default_rng(scene.seed)
        pos = initial_positions(scene, self.geometry, rng)
        vel = p.velocities.copy() if p.velocities is not None else np.zeros((n, 2))
        spin = p.spins.copy() if p.spins is not None else np.zeros((n, 2))
        self.tracers = np.zeros(n, dtype=bool)
        self.tracers[rng.permutation(n)[:round(p.tracer_fraction * n)]] = True
        if p.initial_speed > 0.0:  # drawn last: scenes without it keep their seeded state
            vel, spin = rolling_start(p.initial_speed, p.radius, rng.uniform(0, 2 * math.pi, n))

        depth = INTEGRATORS[scene.integrator.method].stack_depth
        trans = np.zeros((depth, n, 2))
        rot = np.zeros((depth, n, 2))
        trans[0] = pos
        trans[1] = vel * dt
        rot[1] = spin * dt
        # the kernel writes no subnormal number (kernels.fpenv); nor does the start
        for stack in (trans, rot):
            stack[np.abs(stack) < np.finfo(stack.dtype).tiny] = 0.0
        slip = vel + p.radius * np.stack([-spin[:, 1], spin[:, 0]], axis=1)
        # the state in the kernel's slot order (self.order); ``state`` is the user's view
        self._state = State(trans=trans, rot=rot, anchor=np.zeros((n, 2)),
                           image=np.zeros(n, np.int64),
                           rolling=np.hypot(slip[:, 0], slip[:, 1]) < 1e-9,
                           slip_u=np.zeros((n, 2)), wall_since=np.full(n, -1, np.int64),
                           wall_last=np.zeros((n, 4)), step=np.zeros(1, np.int64))
        if self.geometry is not None:
            self._state.image[:] = np.floor_divide(pos[:, 1],
                                                   self.geometry.period).astype(np.int64)
            trans[0, :, 1] -= self._state.image * self.geometry.period
        # rolling spheres: spin angle = anchor + (-y / R, x / R), starting from angle 0
        self._state.anchor[:, 0] = pos[:, 1] / p.radius
        self._state.anchor[:, 1] = -pos[:, 0] / p.radius
        self.order = SphereOrder.identity(n)
        self._view: State | None = None  # the user-order state, once ``state`` handed it out
        self._mean_y0 = float(np.mean(pos[:, 1]))
        self.neighbours = NeighbourList.empty(n, list_capacity, list_capacity)
        self._work = WorkArrays(scratch=np.zeros((4, n, 2)),  # kernel work arrays
                                touched=np.zeros(n, np.bool_),  # all False between steps
                                positions=np.zeros((n, 2)),
                                ticks=empty_cycles())  # a profile plan's stage counts
        self._min_pair_events = min_pair_events
        self._pair_events = np.zeros((0, 4))  # sized to the pair list in _fit_event_buffers
        self._wall_events = np.zeros((max(1 << 14, 4 * n), 7))
        self._n_pair = np.zeros(1, np.int64)
        self._n_wall = np.zeros(1, np.int64)
        self._pair_log: list[np.ndarray] = []
        self._wall_log: list[np.ndarray] = []
        self._drive = NO_DRIVE
        if scene.drive is not None:
            self._drive = DriveTerms(float(scene.drive.amplitude),
                                     2 * math.pi * scene.drive.frequency, 0.0, 0.0)
        self._params = self._make_params(scene)
        self._kernel = compiled_kernel(self.plan) if kernel is None else kernel
        self.sample_steps = max(1, round(sample_interval / dt))
        self._sample_buffer = np.zeros((SAMPLE_BUFFER, 3))
        self._n_samples = np.zeros(1, np.int64)
        self._sample_log: list[np.ndarray] = []
        jit = kernel_module("jit")
        ready_for = getattr(self._kernel, "ready_for", None)  # a kernel of jit.kernel's
        compiling = ready_for is not None and not ready_for(self._kernel_args(0))
        if compiling and on_compile is not None:
            on_compile(jit.compile_estimate())
        t0 = time.perf_counter()
        self._advance(0)  # initial accelerations, and the guards on the initial state
        if compiling:
            jit.record_compile(time.perf_counter() - t0)
        s = self._state
        kernel_module("step").write_sample(s.trans, s.image, self._params.period, p.mass,
                                           1.0 / dt, 0, dt, self._sample_buffer,
                                           self._n_samples)

    # ------------------------------------------------------------------ set-up helpers
    def _make_params(self, scene: Scene) -> Params:
        p = scene.particles
        pc, wc, base = scene.particle_contacts, scene.wall_contacts, scene.base
        geom = self.geometry
        skin = SKIN_FRACTION * p.diameter
        return Params(
            dt=self.dt, inv_dt=1.0 / self.dt, half_dt2=0.5 * self.dt ** 2,
            period=geom.period if geom else 0.0, radius=p.radius, diameter=p.diameter,
            inv_d=1.0 / p.diameter, inv_m=1.0 / p.mass, mass=p.mass,
            r_over_inertia=p.radius / p.inertia,
            k_n=pc.k_n if pc else 0.0, gamma_m=pc.gamma_n * p.mass / 2.0 if pc else 0.0,
            k_w=wc.k_n if wc else 0.0, gamma_mw=wc.gamma_n * p.mass if wc else 0.0,
            mu_s_mg=base.mu_s * p.mass * base.gravity if base else 0.0,
            mu_d_mg=base.mu_d * p.mass * base.gravity if base else 0.0,
            max_overlap=limits.MAX_OVERLAP_FRACTION * p.diameter,
            vmax_dt2=(limits.runaway_speed(scene) * self.dt) ** 2,
            cutoff=p.diameter + skin, half_skin2=(0.5 * skin) ** 2,
            inv_bin=1.0 / geom.walls.bin_size if geom else 0.0,
            wall_reach=wall_list_reach(p.radius),
            slip_hold=(3.5 * base.mu_d * base.gravity * self.dt
                       / INTEGRATORS[scene.integrator.method].damping_stable_h
                       if base else 0.0),
            resort_steps=RESORT_STEPS)

    # ------------------------------------------------------------------ public state
    @property
    def state(self) -> State:
        """The dynamic state, spheres in the user's order (as numbered by the scene). Live: its
        arrays are this simulator's, written into before every run and refreshed after it, so
        changing them changes the run (as a test's corruption of one entry does). While no one
        has asked for it, the kernel's slot-order state is not copied at all."""
        if self._view is None:
            self._view = self._state.copy()
            self._refresh_view()
        return self._view

    @property
    def kernel_state(self) -> State:
        """The state in the kernel's slot order, the order of :attr:`neighbours` (``order.ids``
        maps slots to the user's numbers), for benchmarks that time kernel stages on it. To be
        read: once ``state`` has been handed out, a run starts from that view, so changes go
        through ``state``."""
        self._take_view()
        return self._state

    def _refresh_view(self) -> None:
        """Write the slot-order state into the user's view, if one was handed out."""
        if self._view is not None:
            _permuted_copy(self._state, self._view, self.order.to_user)

    def _take_view(self) -> None:
        """Write the user's view (which may have been changed) into the slot-order state."""
        if self._view is not None:
            _permuted_copy(self._view, self._state, self.order.to_slots)

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return int(self._state.step[0]) * self.dt

    @property
    def step_count(self) -> int:
        """Steps taken since the start."""
        return int(self._state.step[0])

    def _read(self) -> tuple[State, Callable[[np.ndarray], np.ndarray]]:
        """The state the public arrays are read from, and how to put an array of it into the
        user's order (a copy): the handed-out view as it is (it may have been changed since
        the last run), else the slot-order state translated."""
        if self._view is not None:
            return self._view, np.copy
        return self._state, self.order.to_user

    @property
    def positions(self) -> np.ndarray:
        """(n, 2) [m] sphere centres, y wrapped into the channel's period (a copy)."""
        s, user = self._read()
        return user(s.trans[0])

    @property
    def unwrapped_positions(self) -> np.ndarray:
        """(n, 2) [m] sphere centres with y counted across periods (a copy)."""
        s, user = self._read()
        pos = s.trans[0].copy()
        if self.geometry is not None:
            pos[:, 1] += s.image * self.geometry.period
        return user(pos)

    @property
    def velocities(self) -> np.ndarray:
        """(n, 2) [m/s] sphere velocities."""
        s, user = self._read()
        return user(s.trans[1] / self.dt)

    def _spin_level(self, k: int) -> np.ndarray:
        """Level k of the spin stack, rolling spheres' written from their translation."""
        s, user = self._read()
        rot = s.rot.copy()
        if self.scene.base is not None:
            kernel_module("base").slave_rolling_spins(
                s.trans, rot, s.anchor, s.image, self._params.period, s.rolling,
                self.scene.particles.radius)
        return user(rot[k])

    @property
    def spins(self) -> np.ndarray:
        """(n, 2) [rad/s] sphere spins (w_x, w_y), a rolling sphere's written from its translation."""
        return self._spin_level(1) / self.dt

    @property
    def spin_angles(self) -> np.ndarray:
        """(n, 2) [rad]: the integrated horizontal spin (rotation vector components)."""
        return self._spin_level(0)

    @property
    def stage_cycles(self) -> dict[str, int]:
        """A profile plan's cycle counts per stage of the step kernel since the start
        (``kernels/cycles.py``: name -> counter ticks; ``cycles.counter_hz`` converts them to
        seconds); all 0 for other plans."""
        return dict(zip(STAGES, (int(k) for k in self._work.ticks)))

    @property
    def kernel_params(self) -> Params:
        """The scalars the step kernel runs with (for benchmarks timing its stages)."""
        return self._params

    @property
    def drive_terms(self) -> DriveTerms:
        """The kernel's drive: amplitude [m], omega [rad/s], phase [rad] at step ``step``."""
        return self._drive

    @property
    def drive(self) -> Drive | None:
        """The drive as last set (amplitude [m], frequency [Hz]); None without a drive block."""
        return self.scene.drive

    def drive_phase(self, step: int | None = None) -> float:
        """Drive phase [rad] at ``step`` (default: now); X(t) = -A cos(phase)."""
        step = self.step_count if step is None else step
        d = self._drive
        return float(d.phase + d.omega * self.dt * (step - d.step))

    def set_drive(self, amplitude: float, frequency: float) -> None:
        """Change the drive from the next step on, keeping its phase continuous.

        amplitude [m], frequency [Hz] inside ``bounds.DRIVE_BOUNDS``; refused (SceneError, or
        SimulationUnstable if dt could not resolve the faster impacts and ``check`` is on)
        without changing anything.
        """
        if self.scene.drive is None:
            raise SceneError("this scene has no drive block, so its kernel has no drive term; "
                             "add drive: {amplitude: 0.0, frequency: 0.0} to the scene")
        drive = read_drive({"amplitude": amplitude, "frequency": frequency})
        scene = self.scene.with_changes(drive=drive)
        if self.check:
            limits.check_scene(scene)
        phase = math.fmod(self.drive_phase(), 2 * math.pi)
        self._drive = DriveTerms(float(amplitude), 2 * math.pi * frequency, phase,
                                 float(self.step_count))
        self.scene = scene  # the runaway guard scales with the drive
        self._params = self._make_params(scene)

    def set_state(self, state: State) -> None:
        """Continue from ``state`` (e.g. another Simulator's of the same scene): its arrays are
        copied in, the neighbour lists rebuilt and the accelerations evaluated again by this
        simulator's kernel, so a kernel variant (``plan=``) runs on exactly that state. The
        samples and events recorded so far stay this simulator's own."""
        self.state.restore(state)  # the user's view: taken into the slots by _advance
        self.neighbours = NeighbourList.empty(self.scene.particles.count,
                                              self.neighbours.pair_capacity,
                                              self.neighbours.wall_i.shape[0])
        self._advance(0)

    # ------------------------------------------------------------------ running
    def run(self, seconds: float, *, progress: Callable[[int], None] | None = None) -> None:
        """Advance by round(seconds / dt) steps. ``progress(k)`` is called with the steps done
        since the last call. Raises SimulationUnstable, with the state as it was at the start
        of the chunk of at most CHUNK_STEPS steps in which it happened."""
        if not math.isfinite(seconds) or seconds < 0:
            raise SceneError(f"run: seconds = {seconds!r}; allowed: a finite number >= 0")
        self.run_steps(round(seconds / self.dt), progress=progress)

    def run_steps(self, nsteps: int, *, progress: Callable[[int], None] | None = None) -> None:
        """Advance by exactly ``nsteps`` steps (see :meth:`run`)."""
        if isinstance(nsteps, bool) or not isinstance(nsteps, (int, np.integer)) or nsteps < 0:
            raise SceneError(f"run_steps: nsteps = {nsteps!r}; allowed: an integer >= 0")
        remaining = int(nsteps)
        while remaining > 0:
            chunk = min(remaining, CHUNK_STEPS)
            self._advance(chunk)
            remaining -= chunk
            if progress is not None:
                progress(chunk)

    def _fit_event_buffers(self) -> None:
        """Give the (drained) pair-event buffer room for a few steps' worth of events of every
        listed pair: the kernel stops with EVENTS_FULL while the room is below the pair
        capacity, so a buffer smaller than that would never let it step."""
        need = 4 * self.neighbours.pair_capacity
        if self._pair_events.shape[0] < need:
            assert self._n_pair[0] == 0, "pair events must be drained before resizing"
            self._pair_events = np.zeros((max(self._min_pair_events, need), 4))

    def _advance(self, nsteps: int) -> None:
        self._take_view()
        try:
            self._advance_slots(nsteps)
        finally:
            self._refresh_view()

    def _advance_slots(self, nsteps: int) -> None:
        self._drain_events()
        self._fit_event_buffers()
        logs = (self._pair_log, self._wall_log, self._sample_log)
        checkpoint = (self._state.copy(), self.neighbours.copy(), self.order.copy(),
                      [len(g) for g in logs])
        done = 0
        while True:
            status, steps, particle, value = self._call(nsteps - done)
            done += steps
            self._state.step[0] += steps
            if particle >= 0:
                particle = self.order.ids[particle]  # the user's number
            self._drain_events()
            if status == NEIGHBOURS_FULL:
                self.neighbours = self.neighbours.grown()
                self._fit_event_buffers()
            elif status == EVENTS_FULL and steps == 0:
                # the buffers were drained before the call: they can never have room
                raise RuntimeError("event buffers smaller than one step's events (a bug)")
            elif status in (NOT_FINITE, OVERLAP, RUNAWAY):
                t = (int(self._state.step[0]) + 1) * self.dt
                self._state.restore(checkpoint[0])
                self.neighbours = checkpoint[1]
                self.order = checkpoint[2]
                for log, keep in zip(logs, checkpoint[3]):
                    del log[keep:]  # events and samples past the restored state
                raise SimulationUnstable(self._describe(status, particle, value, t),
                                         time=t, particle=int(particle))
            if status == DONE and done >= nsteps:
                return

    def _describe(self, status: int, particle: int, value: float, t: float) -> str:
        where = f"at t = {t:.6g} s, particle {particle}"
        if status == NOT_FINITE:
            return f"the state became NaN/infinite {where}"
        if status == OVERLAP:
            d = self.scene.particles.diameter
            return (f"overlap of {value:.3g} m = {100 * value / d:.0f} % of the diameter {where} "
                    f"(allowed: {100 * limits.MAX_OVERLAP_FRACTION:.0f} %); the contacts are "
                    f"too soft or dt too large (largest dt resolving the contacts: "
                    f"{limits.max_stable_dt(self.scene):.3g} s)")
        limit = limits.runaway_speed(self.scene)
        digits = next(n for n in (3, 6, 9, 17) if f"{value:.{n}g}" != f"{limit:.{n}g}")
        return (f"runaway energy {where}: speed {value:.{digits}g} m/s exceeds "
                f"{limit:.{digits}g} m/s")

    def _kernel_args(self, nsteps: int) -> tuple:
        """The step kernel's arguments for a call of ``nsteps`` steps."""
        walls = self.geometry.walls.arrays if self.geometry is not None else _NO_WALLS
        buffers = EventBuffers(self._pair_events, self._n_pair, self._wall_events,
                               self._n_wall, self._sample_buffer, self._n_samples)
        return (nsteps, int(self._state.step[0]), self._state.kernel_arrays(),
                self.neighbours.kernel_arrays(), self.order.kernel_arrays(), walls, buffers,
                self._work, self.sample_steps, self._params, self._drive)

    def _call(self, nsteps: int):
        return self._kernel(*self._kernel_args(nsteps))

    def _drain_events(self) -> None:
        """Move the kernel's buffered events and samples to the logs: spheres renamed from
        slots to the user's numbers (a pair as i < j), and the events of a step sorted by
        sphere, so the log does not depend on the slot order."""
        ids = self.order.ids
        k = int(self._n_pair[0])
        if k:
            ev = self._pair_events[:k].copy()
            a, b = ids[ev[:, 0].astype(np.int64)], ids[ev[:, 1].astype(np.int64)]
            ev[:, 0], ev[:, 1] = np.minimum(a, b), np.maximum(a, b)
            self._pair_log.append(ev[np.lexsort((ev[:, 1], ev[:, 0], ev[:, 3]))])
            self._n_pair[0] = 0
        k = int(self._n_wall[0])
        if k:
            ev = self._wall_events[:k].copy()
            ev[:, 0] = ids[ev[:, 0].astype(np.int64)]
            self._wall_log.append(ev[np.lexsort((ev[:, 0], ev[:, 2]))])
            self._n_wall[0] = 0
        k = int(self._n_samples[0])
        if k:
            self._sample_log.append(self._sample_buffer[:k].copy())
            self._n_samples[0] = 0

    def forget(self, *, samples_before: float, events_before: float) -> None:
        """Drop the drift samples logged before ``samples_before`` [s] and the contact events
        that ended before ``events_before`` [s] of simulated time, a logged chunk (one call's
        worth) at a time: the logs otherwise grow with the run (twin_node with the standard
        scene grew by 0.55 GB in a simulated hour), and a program that runs for days and reads
        only a recent window (the twin) keeps its memory bounded. Observables asked about
        earlier times then see only what is left."""
        # each log is in time order, and each chunk is sorted by the column that ends it
        _drop_leading(self._sample_log, lambda c: c[-1, 0] < samples_before)
        step = events_before / self.dt
        _drop_leading(self._pair_log, lambda c: c[-1, 3] < step)
        _drop_leading(self._wall_log, lambda c: c[-1, 2] < step)

    def logged_rows(self) -> dict[str, int]:
        """Rows held by the logs: ``samples``, ``pair_events`` and ``wall_events``."""
        return {name: sum(len(c) for c in log) for name, log in
                (("samples", self._sample_log), ("pair_events", self._pair_log),
                 ("wall_events", self._wall_log))}

    # ------------------------------------------------------------------ observables
    @property
    def samples(self) -> np.ndarray:
        """(k, 3): time [s], sphere-averaged y displacement [m], translational KE [J], every
        ``sample_interval`` from t = 0."""
        return self.samples_since(-np.inf)

    def samples_since(self, since: float) -> np.ndarray:
        """The rows of :attr:`samples` from time ``since`` [s] on (to half a step). Only the
        logged chunks that reach that far back are joined, so a short window of a long run
        (the twin's drift, every frame) costs the window, not the run."""
        cut = since - 0.5 * self.dt
        parts = [self._sample_buffer[:self._n_samples[0]]]
        for chunk in reversed(self._sample_log):
            if len(parts[-1]) and parts[-1][0, 0] < cut:
                break  # the parts taken already reach back past the window
            parts.append(chunk)
        s = np.concatenate(parts[::-1])
        s = s[s[:, 0] >= cut]
        s[:, 1] -= self._mean_y0
        return s

    def drift_velocity(self, *, since: float = 0.0, blocks: int = 10) -> Estimate:
        """Mean velocity along y [m/s] (negative: towards -y, the paper's drift) after ``since``."""
        s = self.samples_since(since)
        return drift_velocity(s[:, 0], s[:, 1], blocks=blocks)

    @property
    def wall_events(self) -> np.ndarray:
        """(k, 7): (particle, first step in contact, first step apart, vx [m/s], vy [m/s],
        item, other item) of each finished side-wall contact, with the velocity as it ended;
        the items are the wall segment (s >= 0) or vertex (-1 - v) with the largest and the
        second-largest overlap in its last step in contact (equal when it touched one), of
        ``geometry.walls``: ``geometry.contact_faces`` names the face."""
        return np.concatenate(self._wall_log) if self._wall_log else np.zeros((0, 7))

    @property
    def pair_events(self) -> np.ndarray:
        """(k, 4): (i, j, first step in contact, first step apart) of finished contacts."""
        return np.concatenate(self._pair_log) if self._pair_log else np.zeros((0, 4))

    def post_collision_angles(self, *, since: float = 0.0, by_face: bool = False
                              ) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
        """[deg] see :func:`observables.post_collision_angles`, of the side-wall contacts that
        ended after ``since`` [s]. With ``by_face``: (angles, faces), faces the name (of
        ``geometry.FACES``) of the face each contact ended on (``ChannelGeometry.contact_faces``:
        the wall item with the largest overlap in the contact's last step in contact)."""
        ev = self.wall_events
        ev = ev[ev[:, 2] * self.dt >= since]
        angles = post_collision_angles(ev)
        if not by_face:
            return angles
        faces = (self.geometry.contact_faces(ev) if self.geometry is not None
                 else np.zeros(0, dtype="<U6"))
        return angles, faces

    def contact_durations(self, *, since: float = 0.0) -> np.ndarray:
        """[s] durations of sphere-sphere contacts that began after ``since``."""
        ev = self.pair_events
        ev = ev[ev[:, 2] * self.dt >= since]
        return contact_durations(ev[:, 2], ev[:, 3], self.dt)

    def wall_contact_durations(self, *, since: float = 0.0) -> np.ndarray:
        """[s] durations of side-wall contacts that began after ``since``."""
        ev = self.wall_events
        ev = ev[ev[:, 1] * self.dt >= since]
        return contact_durations(ev[:, 1], ev[:, 2], self.dt)

    def mean_contact_duration(self, *, since: float = 0.0) -> Estimate:
        """Mean duration [s] of the sphere-sphere contacts that began after ``since`` [s], with
        its standard error."""
        return mean_estimate(self.contact_durations(since=since))

    def kinetic_energy(self) -> float:
        """Translational plus rotational kinetic energy [J]."""
        p = self.scene.particles
        v, w = self.velocities, self.spins
        return 0.5 * p.mass * float(np.sum(v * v)) + 0.5 * p.inertia * float(np.sum(w * w))


def _drop_leading(log: list[np.ndarray], old: Callable[[np.ndarray], bool]) -> None:
    """Remove the chunks at the start of ``log`` for which ``old(chunk)`` holds."""
    k = 0
    while k < len(log) and old(log[k]):
        k += 1
    del log[:k]
