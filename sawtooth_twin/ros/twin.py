# SPDX-License-Identifier: MIT
"""The twin's logic without ROS: frames of simulated time, drive commands, drift window, reset.

The node (``node.py``) only converts what this class returns into messages and back; every rule
about time, commands and failure lives here, so it is tested without a ROS graph and an offline
replay (``recording/verify.py``) follows exactly the same rules.

Time: the twin's clock is an integer number of nanoseconds, ``epoch_ns`` (the clock at the last
reset) plus the simulator's steps times dt, so stamps are exact and never go back, not even
across a reset. Frames end on whole steps: frame k after a change of rate ends at step
``origin + round(k / (rate dt))``.

Lockstep (:class:`Lockstep`, what the simulation standard's StepSimulation and SimulateSteps
run): exactly N steps from where the twin stands, in slices that end at every frame end on the
way, so that the frames that fall due are those of a free run, bit for bit.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..engine.scene import Drive, Scene
from ..engine.simulator import Simulator
from ..errors import SceneError, SimulationUnstable
from .commands import COMMAND_RANGES, RATE_RANGE, WINDOW_RANGE, CommandRejected, checked_value

# [steps] the longest slice of a lockstep request: between two slices the node publishes what
# fell due, reports progress and serves other callbacks (a cancel among them); 1000 steps of
# the standard scene take a few milliseconds
STEP_SLICE = 1000


@dataclass(frozen=True)
class Frame:
    """What the twin publishes at the end of a frame.

    stamp_ns: twin clock [ns]; positions (n, 2) [m] wrapped into the channel; velocities (n, 2)
    [m/s]; rotation_vectors (n, 2) [rad] (integrated spin); drift: mean v_y [m/s] over the drift
    window (NaN until two samples exist); kinetic_energy [J]."""
    stamp_ns: int
    positions: np.ndarray
    velocities: np.ndarray
    rotation_vectors: np.ndarray
    drift: float
    kinetic_energy: float


def with_drive(scene: Scene, amplitude: float, frequency: float) -> Scene:
    """The scene driven at ``amplitude`` [m] and ``frequency`` [Hz]: the twin always has a drive
    term, since commands may switch it on."""
    return scene.with_changes(drive=Drive(amplitude=amplitude, frequency=frequency))


class Twin:
    """A Simulator advanced in frames, with validated drive commands.

    ``scene`` must have a drive block (see :func:`with_drive`). ``publish_rate`` [Hz of
    simulated time], ``drift_window`` [s]; ``on_compile``: as ``Simulator``'s (told before
    the step kernel compiles).
    """

    def __init__(self, scene: Scene, *, publish_rate: float, drift_window: float,
                 on_compile: Callable[[float], None] | None = None) -> None:
        if scene.drive is None:
            raise SceneError("the twin needs a scene with a drive block (see twin.with_drive)")
        self.scene = scene
        self.sim = Simulator(scene, sample_interval=min(0.01, 1.0 / publish_rate),
                             on_compile=on_compile)
        self.dt_ns = round(scene.integrator.dt * 1e9)
        if abs(self.dt_ns - scene.integrator.dt * 1e9) > 1e-6 * self.dt_ns:
            raise SceneError(f"integrator.dt = {scene.integrator.dt!r} s is not a whole number "
                             f"of nanoseconds; the twin's stamps need one")
        self.epoch_ns = 0
        self.unstable: str | None = None  # the engine's message once it has failed
        self.resets = 0
        self.publish_rate = checked_value("publish_rate", publish_rate, *RATE_RANGE)
        self.drift_window = checked_value("drift_window", drift_window, *WINDOW_RANGE)
        self._origin_step = 0
        self._frame = 0

    # ------------------------------------------------------------------ clock
    @property
    def time_ns(self) -> int:
        """The twin clock [ns]."""
        return self.epoch_ns + self.sim.step_count * self.dt_ns

    @property
    def time(self) -> float:
        """The twin clock [s]."""
        return self.time_ns * 1e-9

    def next_frame_step(self) -> int:
        """The simulator step at which the next frame ends."""
        return self._origin_step + round((self._frame + 1) / (self.publish_rate * self.sim.dt))

    # ------------------------------------------------------------------ settings
    def set_publish_rate(self, rate: float) -> None:
        """Change the frame rate [Hz of simulated time] from the current step on."""
        self.publish_rate = checked_value("publish_rate", rate, *RATE_RANGE)
        self._origin_step = self.sim.step_count
        self._frame = 0

    def set_drift_window(self, seconds: float) -> None:
        """Set the drift speed's averaging window [s] (CommandRejected outside WINDOW_RANGE)."""
        self.drift_window = checked_value("drift_window", seconds, *WINDOW_RANGE)

    def command(self, name: str, value: object) -> Drive:
        """Apply a drive command ('amplitude' [m] or 'frequency' [Hz]) from the next step on;
        returns the new drive. CommandRejected (nothing changed): see :meth:`set_drive`."""
        if name not in COMMAND_RANGES:
            raise CommandRejected(f"unknown command {name!r}; allowed: "
                                  f"{', '.join(COMMAND_RANGES)}")
        drive = self.sim.drive
        new = {"amplitude": drive.amplitude, "frequency": drive.frequency, name: value}
        return self.set_drive(new["amplitude"], new["frequency"])

    def set_drive(self, amplitude: object, frequency: object) -> Drive:
        """Set both drive values at once from the next step on. CommandRejected (nothing
        changed) when a value is not a finite number in COMMAND_RANGES or the engine cannot
        resolve the impacts the drive would cause."""
        a = checked_value("amplitude", amplitude, *COMMAND_RANGES["amplitude"])
        f = checked_value("frequency", frequency, *COMMAND_RANGES["frequency"])
        try:
            self.sim.set_drive(a, f)
        except (SceneError, SimulationUnstable) as exc:
            raise CommandRejected(f"amplitude {a:g} m at {f:g} Hz: {exc}") from exc
        return self.sim.drive

    @property
    def next_frame_time(self) -> float:
        """The twin clock [s] at the end of the next frame."""
        return (self.epoch_ns + self.next_frame_step() * self.dt_ns) * 1e-9

    # ------------------------------------------------------------------ running
    def advance_frame(self) -> Frame:
        """Run to the end of the next frame and return it (see :meth:`advance`)."""
        self.advance()
        return self.frame()

    def advance(self) -> None:
        """Run to the end of the next frame (see :meth:`run_towards`)."""
        self.run_towards(self.next_frame_step())

    def run_towards(self, step: int) -> bool:
        """Run to simulator step ``step`` (not before the current one), or to the end of the
        next frame if that comes first; True when it stopped at the frame's end (:meth:`frame`
        is then the frame to publish). SimulationUnstable marks the twin unstable (the
        simulator keeps its last good state) until :meth:`reset`."""
        if self.unstable is not None:
            raise SimulationUnstable(f"the twin is stopped: {self.unstable}; reset it")
        end = min(step, self.next_frame_step())
        try:
            self.sim.run_steps(end - self.sim.step_count)
        except SimulationUnstable as exc:
            self.unstable = str(exc)
            raise
        # the twin reads only the drift samples of its window (up to the longest allowed, so
        # a longer window set later finds them) and no contact event: without this the logs
        # grow with every simulated second
        self.sim.forget(samples_before=self.sim.time - WINDOW_RANGE[1],
                        events_before=self.sim.time)
        if end < self.next_frame_step():
            return False
        self._frame += 1
        return True

    def frame(self) -> Frame:
        """The current state as a Frame."""
        sim = self.sim
        drift = sim.drift_velocity(since=sim.time - self.drift_window, blocks=1).mean
        return Frame(stamp_ns=self.time_ns, positions=sim.positions, velocities=sim.velocities,
                     rotation_vectors=sim.spin_angles, drift=drift,
                     kinetic_energy=sim.kinetic_energy())

    def reset(self) -> None:
        """Start again from the scene's initial state with the current drive; the clock goes
        on from where it is."""
        drive = self.sim.drive
        self.epoch_ns = self.time_ns
        self.sim = Simulator(with_drive(self.scene, drive.amplitude, drive.frequency),
                             sample_interval=self.sim.sample_steps * self.sim.dt)
        self.unstable = None
        self.resets += 1
        self._origin_step = 0
        self._frame = 0


class Lockstep:
    """A request to run ``steps`` physics steps (a whole number >= 0; ValueError otherwise)
    from where ``twin`` stands, one slice at a time (:meth:`advance`)."""

    def __init__(self, twin: Twin, steps: int) -> None:
        if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < 0:
            raise ValueError(f"steps = {steps!r}; allowed: a whole number >= 0")
        self.twin = twin
        self.steps = int(steps)
        self.completed = 0  # steps run so far

    @property
    def remaining(self) -> int:
        """Steps still to run."""
        return self.steps - self.completed

    def advance(self) -> bool:
        """Run the next slice: to the end of the request, or STEP_SLICE steps, or to the end of
        the next frame, whichever comes first; True when a frame ended (``twin.frame()`` is the
        frame to publish). SimulationUnstable as :meth:`Twin.run_towards` (the steps before the
        failure count as completed)."""
        sim = self.twin.sim
        before = sim.step_count
        try:
            return self.twin.run_towards(before + min(self.remaining, STEP_SLICE))
        finally:
            self.completed += sim.step_count - before
