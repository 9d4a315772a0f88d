# SPDX-License-Identifier: MIT
"""What the twin node reports on ``/diagnostics``: one DiagnosticStatus named after the node (its
fully qualified name, so each rig has its own), hardware id = its namespace, every value a
finite number or a word; and the routine status, which puts every warning that holds into one
message so that none hides another. A recording that stopped on a write error is an ERROR from
then on ("recording stopped: ..."), in every status the node sends, the twin running on."""
from __future__ import annotations

import math
import time
from typing import Callable

from .input_pressure import InputPressure
from .twin import Twin

DIAGNOSTICS_PERIOD = 1.0  # [s of simulated time] between routine diagnostics
HEARTBEAT_PERIOD = 1.0  # [s wall] diagnostics at least this often while paused or stopped


class Health:
    """The node's counts that diagnostics report besides the twin's own state: refused inputs
    (``rejections``, the last one's text), frames published late against their wall-clock
    schedule (paced runs only), the measured real-time factor, the commands received and
    dropped (``pressure``), why the recording stopped (``recording_stopped``, None while it
    runs or when there is none); and when diagnostics are due."""

    def __init__(self) -> None:
        self.pressure = InputPressure()
        self.recording_stopped: str | None = None
        self.rejections = 0
        self.last_problem = ""
        self.measured_rtf: float | None = None  # [x real time], None until measured
        self.late_frames = 0  # frames published more than one publish period late
        self.lateness_max = 0.0  # [publish periods], largest since the last diagnostics
        self.next_due = 0.0  # [s of simulated time] of the next routine diagnostics
        self.last_sent_wall = -math.inf  # [s, time.monotonic] of the last diagnostics

    def rejected(self, what: str, exc: Exception) -> str:
        """Count a refused input; the text that reports it."""
        self.rejections += 1
        self.last_problem = f"{what}: {exc}"
        return f"rejected {what}: {exc}"

    def frame_late(self, periods: float) -> None:
        """A frame went out ``periods`` publish periods after it was due."""
        self.lateness_max = max(self.lateness_max, periods)
        self.late_frames += periods > 1.0

    def due(self, sim_time: float) -> bool:
        """True (and the next one scheduled) when routine diagnostics are due at ``sim_time``."""
        if sim_time < self.next_due:
            return False
        self.next_due = sim_time + DIAGNOSTICS_PERIOD
        return True

    def heartbeat_due(self, standing: bool) -> bool:
        """Diagnostics on wall time while the simulated clock stands (``standing``: paused,
        unstable) or crawls, so that an aggregator does not mark the twin stale."""
        quiet = time.monotonic() - self.last_sent_wall
        return standing and quiet >= 0.5 * HEARTBEAT_PERIOD or quiet >= 2.0 * HEARTBEAT_PERIOD

    def standing(self, level: str, message: str) -> tuple[str, str]:
        """(level, message) of a status sent at an event, with the error that stands: a
        stopped recording makes every status ERROR and leads its message."""
        if self.recording_stopped is None:
            return level, message
        return "ERROR", f"recording stopped: {self.recording_stopped}; {message}"

    def values(self, twin: Twin, *, paused: bool, real_time_factor: float,
               live, recorder=None) -> dict[str, object]:
        """The status values now (``live``: the rerun stream or None; ``recorder``: the
        McapRecorder or None); marks them sent, which starts the next lateness maximum."""
        sim = twin.sim
        drive = sim.drive
        values = {"simulated_time_s": twin.time,
                  "target_real_time_factor": real_time_factor,
                  "kinetic_energy_J": sim.kinetic_energy(), "spheres": sim.scene.particles.count,
                  "amplitude_m": drive.amplitude, "frequency_hz": drive.frequency,
                  "rejected_inputs": self.rejections, "last_rejection": self.last_problem,
                  "paused": str(paused), "resets": twin.resets,
                  "stability": twin.unstable or "ok"}
        if self.measured_rtf is not None:  # left out until a second of running measured it
            values["real_time_factor"] = self.measured_rtf
        rates = self.pressure.rates()
        values.update(commands_received_per_s=rates.received_per_s,
                      commands_dropped_per_s=rates.dropped_per_s,
                      commands_received=self.pressure.received_total,
                      commands_dropped=self.pressure.dropped_total)
        if recorder is not None:
            values["recording"] = (f"stopped: {self.recording_stopped}"
                                   if self.recording_stopped is not None
                                   else "closed" if recorder.closed else "writing")
            values["recorded_messages"] = recorder.message_count
        if live is not None:
            c = live.counts()
            values.update(rerun_frames_sent=c.frames_sent, rerun_frames_dropped=c.frames_dropped,
                          rerun_messages_dropped=c.messages_dropped,
                          rerun_connected=str(c.connected), rerun_connections=c.connections)
        if real_time_factor > 0:
            values["frame_lateness_max_periods"] = self.lateness_max
            values["late_frames"] = self.late_frames
            self.lateness_max = 0.0
        self.last_sent_wall = time.monotonic()
        return values

    def routine(self, twin: Twin, *, paused: bool, real_time_factor: float, live,
                clock_topic: str, clocks: Callable[[], int],
                standing: str = "paused") -> tuple[str, str]:
        """The routine status (level, message): ERROR while unstable, OK ``standing`` ("paused"
        or "stopped") while paused, else every warning that holds (several clocks, behind real
        time -- saying whether commands arriving faster than it can apply them are why --
        commands dropped, the rerun stream stopped or not taken), joined into one WARN, or OK
        "running"; a stopped recording makes it ERROR and leads (:meth:`standing`).
        ``clocks()`` counts the publishers on ``clock_topic``."""
        if twin.unstable is not None:
            return self.standing("ERROR", f"simulation unstable: {twin.unstable}")
        if paused:
            return self.standing("OK", standing)
        warnings = []
        n = clocks()
        if n > 1:
            warnings.append(f"{n} publishers on {clock_topic}: sim-time nodes see several "
                            "clocks; remap /clock per rig (-r /clock:=clock)")
        rtf = self.measured_rtf
        rates = self.pressure.rates()
        flood = (f"commands arrive faster than it can apply them: {rates.received_per_s:.0f}/s "
                 f"received, {rates.dropped_per_s:.0f}/s dropped on "
                 f"{', '.join(rates.dropping)}")
        if real_time_factor > 0 and rtf is not None and rtf < 0.9 * real_time_factor:
            behind = f"running at {rtf:.2f} x real time, below the {real_time_factor:g} asked"
            warnings.append(f"{behind}, because {flood}" if rates.dropping else
                            f"{behind}: the simulation is slower than asked (commands are not "
                            f"why: {rates.received_per_s:.0f}/s, none dropped)")
        elif rates.dropping:
            warnings.append(flood)
        if live is not None:
            c = live.counts()
            if c.error is not None:
                warnings.append(f"rerun stream stopped: {c.error}")
            elif not c.connected:
                warnings.append(f"rerun viewer at {live.url} not taking frames "
                                f"({c.frames_dropped} dropped so far)")
        if warnings:
            return self.standing("WARN", "; ".join(warnings))
        return self.standing("OK", "running")
