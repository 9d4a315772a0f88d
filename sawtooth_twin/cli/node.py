# SPDX-License-Identifier: MIT
"""``sawtooth-twin node``: the twin node (``twin_node``); arguments after it go to ROS.
``--rerun-spawn`` first opens a rerun viewer and streams the run to it live."""
from __future__ import annotations

import argparse
import socket
import sys
import time

from ..dependencies import require

SPAWN = "--rerun-spawn"
SPAWN_WAIT = 15.0  # [s wall] for a spawned viewer to listen


def add_parser(sub) -> None:
    """Register ``node``."""
    p = sub.add_parser("node", help="run the twin node (twin_node); [--rerun-spawn] first: "
                                    "open a rerun viewer and stream to it live",
                       add_help=False)
    p.add_argument("ros_args", nargs=argparse.REMAINDER)  # see cli.ROS_PROGRAMS
    p.set_defaults(func=run)


def spawn_viewer(program: str) -> str | None:
    """Start a rerun viewer (or find the one already listening) and return its URL; None,
    after one line on stderr starting with ``program``, when it cannot start."""
    rr = require("rerun")  # optional: one line when it is not installed
    # rerun loads only when a viewer is asked for
    from ..viz.sink import APP_ID, viewer_executable
    from ..viz.url import DEFAULT_URL, host_port

    host, port = host_port(DEFAULT_URL)
    try:
        rr.spawn(port=port, connect=False, executable_path=viewer_executable(),
                 recording=rr.RecordingStream(APP_ID))   # without a recording it does nothing
    except RuntimeError as exc:    # no viewer executable
        print(f"{program}: cannot open the rerun viewer: {exc}", file=sys.stderr)
        return None
    give_up = time.monotonic() + SPAWN_WAIT
    while True:   # a viewer that cannot open a window (no display) exits without a word
        try:
            socket.create_connection((host, port), timeout=1.0).close()
            return DEFAULT_URL
        except OSError:
            if time.monotonic() > give_up:
                print(f"{program}: the rerun viewer did not start listening on port {port} "
                      f"within {SPAWN_WAIT:g} s (no display? stream to a rerun server "
                      "instead: -p rerun:=URL)", file=sys.stderr)
                return None
            time.sleep(0.2)


def run(args: argparse.Namespace) -> int:
    """twin_node's exit status (2 when the viewer cannot be opened)."""
    from ..ros.node import main  # rclpy and the engine load only for this subcommand

    ros_args = list(args.ros_args)
    if ros_args[:1] == [SPAWN]:
        ros_args = ros_args[1:]
        url = spawn_viewer("sawtooth-twin node")
        if url is None:
            return 2
        ros_args += ["--ros-args", "-p", f"rerun:={url}"]
    return main([sys.argv[0], *ros_args])
