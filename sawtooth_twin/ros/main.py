# SPDX-License-Identifier: MIT
"""The ``main()`` of the package's ROS 2 programs, in Jazzy's shape: ``rclpy.init()``, spin,
``finally`` destroys the node and shuts rclpy down (``with rclpy.init()`` is newer than Jazzy).

Signals: SIGINT (Ctrl-C, also sent to a background job, whose inherited "ignore" is overridden)
and SIGTERM (``kill``, systemd, ``docker stop``, launch) both end the program cleanly with exit
status 0. rclpy's own handlers are not installed (``SignalHandlerOptions.NO``): they shut the
context down from another thread while a timer callback may be publishing, which fails with
"publisher's context is invalid", and every later log line with "Failed to publish log message
to rosout". Here a signal only sets a flag; the spin loop, in the main thread, stops between
two callbacks, then the node is closed (the twin stops its timers and closes its recording,
logging it), given ROSOUT_LINGER for its last log lines to leave, and destroyed while the
context is still valid, and only then is rclpy shut down. A signal that
arrives before the node is spinning (while the scene is built) interrupts at once; one that
arrives while shutting down is ignored (that takes milliseconds).
"""
from __future__ import annotations

import signal
import sys
import time
from contextlib import contextmanager
from typing import Callable, Iterator

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

SIGNALS = (signal.SIGINT, signal.SIGTERM)
POLL = 0.1  # [s wall] longest wait of the spin loop, so a signal is seen this soon
# [s wall] between a program's last log line and destroying its node: a line logged just
# before the node (and its /rosout writer) is destroyed was lost once under load, never to
# reach /rosout (tests/ros/test_rigs.py, SIGTERM to a rig), as if the middleware had not sent
# it yet when its writer went away
ROSOUT_LINGER = 0.5


class StopRequest:
    """The signal handler: records the first signal and asks the spin loop to stop; while
    ``interrupt`` is set (the node is being built) it raises KeyboardInterrupt instead, so a
    long start-up can be cut short; once ``closing`` is set, signals are ignored."""

    def __init__(self) -> None:
        self.signal: signal.Signals | None = None
        self.interrupt = False
        self.closing = False

    def __call__(self, signum: int, frame) -> None:
        """The signal handler: remember the first signal and start the shutdown."""
        if self.closing or self.signal is not None:
            return
        self.signal = signal.Signals(signum)
        if self.interrupt:
            raise KeyboardInterrupt


@contextmanager
def destroyed_on_error(node: rclpy.node.Node) -> Iterator[None]:
    """Wrap the part of a node's constructor after ``super().__init__()``: if it raises (a
    refused parameter, a signal while starting), the node is destroyed before the error leaves
    the constructor. :func:`run` never gets such a node to destroy, and left to the garbage
    collector it would be torn down after rclpy shut down, out of the usual order."""
    try:
        yield
    except BaseException:
        node.destroy_node()
        raise


def run(program: str, make_node: Callable[[], rclpy.node.Node], *,
        until_finished: Callable[[rclpy.node.Node], bool], args: list[str] | None,
        refused: tuple[type[Exception], ...],
        exit_status: Callable[[rclpy.node.Node], int] = lambda node: 0) -> int:
    """Create and spin one node; exit status 0 (also on SIGINT or SIGTERM), or 2 (one line on
    stderr) when creating it raises one of ``refused``, or what ``exit_status(node)`` says once
    the node is closed (a fault it ran through). With ``until_finished(node)`` true the spin
    also ends when the node's ``finished`` future completes."""
    stop = StopRequest()
    previous = {s: signal.signal(s, stop) for s in SIGNALS}
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = executor = None
    status = 0
    try:
        if stop.signal is None:
            stop.interrupt = True
            node = make_node()
            stop.interrupt = False
            executor = SingleThreadedExecutor()
            executor.add_node(node)
            wait_for_finish = until_finished(node)
            while stop.signal is None and not (wait_for_finish and node.finished.done()):
                executor.spin_once(timeout_sec=POLL)
        if stop.signal is not None:
            if node is None:
                print(f"{program}: {stop.signal.name} while starting: stopped", file=sys.stderr)
            else:
                node.get_logger().info(f"{stop.signal.name}: stopping")
    except (KeyboardInterrupt, ExternalShutdownException):
        if node is None:
            name = stop.signal.name if stop.signal is not None else "interrupted"
            print(f"{program}: {name} while starting: stopped", file=sys.stderr)
    except refused as exc:
        print(f"{program}: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 2
    finally:
        stop.interrupt, stop.closing = False, True
        if executor is not None:
            executor.shutdown()
        if node is not None:
            close = getattr(node, "close", None)
            if close is not None:
                close()  # its last log lines (the recording closed) ...
            time.sleep(ROSOUT_LINGER)  # ... leave before the node's rosout writer goes
            status = exit_status(node)  # after closing, which may be what met the fault
            node.destroy_node()
        rclpy.try_shutdown()
        for s, handler in previous.items():
            signal.signal(s, handler)
    return status
