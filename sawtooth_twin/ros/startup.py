# SPDX-License-Identifier: MIT
"""The twin node's start: the engine built in a worker thread while the node stays responsive.

The first run of a scene shape on a machine compiles its step kernel (tens of seconds; cached
afterwards, ``engine/kernels/jit.py``). A node that built it in its constructor would sit
silent with its parameter services advertised and unanswered. ``twin_node`` therefore builds
the twin (scene packing, kernel compile or load, the first accelerations) in a daemon thread
and creates its topics, services and parameter services only when it is built: a service that
shows up answers at once. Meanwhile ``/diagnostics`` carries the node's status "starting" every
second (with the expected compile time when it compiles), and a signal ends the program at
once (the thread is a daemon: nothing of it is kept).
"""
from __future__ import annotations

import threading
import time
from concurrent.futures import Future
from typing import Callable, Generic, TypeVar

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

import msg_adapters as ma

from .diagnostics import HEARTBEAT_PERIOD
from .interface import TOPICS

POLL = 0.05  # [s wall] between looks at the build, so the node starts this soon after it
T = TypeVar("T")


class BackgroundBuild(Generic[T]):
    """``build()`` run in a daemon thread for ``node``, which reports "starting" on
    /diagnostics (status name and hardware id as its routine diagnostics) until it is done;
    then ``on_built(result)`` runs in the node's executor, or the build's exception is raised
    there (the program's spin loop ends with it as if the constructor had raised it).
    ``message`` is the status message, which the build may change (e.g. when it compiles)."""

    def __init__(self, node: Node, build: Callable[[], T],
                 on_built: Callable[[T], None]) -> None:
        self.message = "starting: building the engine"
        self.started = time.monotonic()
        self._node = node
        self._on_built = on_built
        self._result: Future = Future()
        diagnostics = TOPICS["diagnostics"]
        self._pub = node.create_publisher(diagnostics.type, diagnostics.name, diagnostics.qos)
        self._last_status = -HEARTBEAT_PERIOD
        self._timer = node.create_timer(POLL, self._poll,
                                        clock=Clock(clock_type=ClockType.STEADY_TIME))
        threading.Thread(target=self._run, args=(build,), name="engine-build",
                         daemon=True).start()

    @property
    def seconds(self) -> float:
        """Wall seconds since the build started."""
        return time.monotonic() - self.started

    def _run(self, build: Callable[[], T]) -> None:
        try:
            self._result.set_result(build())
        except BaseException as exc:  # handed to the node's thread, raised there
            self._result.set_exception(exc)

    def _poll(self) -> None:
        if not self._result.done():
            if time.monotonic() - self._last_status >= HEARTBEAT_PERIOD:
                self._last_status = time.monotonic()
                self._pub.publish(self._status())
            return
        self.cancel()
        self._on_built(self._result.result())  # raises the build's error, if it failed

    def _status(self) -> DiagnosticArray:
        node = self._node
        return ma.diagnostic_array([ma.Status(
            name=node.get_fully_qualified_name(), level="OK", message=self.message,
            hardware_id=node.get_namespace(),
            values={"state": "starting", "starting_for_s": round(self.seconds, 1)})],
            stamp_ns=0)

    def cancel(self) -> None:
        """Stop reporting and polling (the build thread, if still running, is left to end with
        the process)."""
        if self._timer is not None:
            self._timer.cancel()
            self._node.destroy_timer(self._timer)
            self._node.destroy_publisher(self._pub)
            self._timer = None
