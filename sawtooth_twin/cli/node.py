"""``sawtooth-twin node``: the twin node (``twin_node``); arguments after it go to ROS.
``--rerun-spawn`` first opens a rerun viewer and streams the run to it live."""
from __future__ import annotations

import argparse
import sys


def add_parser(sub) -> None:
    """Register ``node``."""
    p = sub.add_parser("node", help="run the twin node (twin_node); --rerun-spawn: watch it "
                                    "live in a rerun viewer", add_help=False)
    p.add_argument("--rerun-spawn", action="store_true",
                   help="open a rerun viewer and stream to it (sets -p rerun:=URL)")
    p.add_argument("ros_args", nargs=argparse.REMAINDER)
    p.set_defaults(func=run)


def spawn_viewer() -> str:
    """Start a rerun viewer (or find the one already listening) and return its URL;
    ViewerError when it cannot start."""
    # rerun loads only when a viewer is asked for
    import rerun as rr

    from ..viz.sink import ViewerError, viewer_executable
    from ..viz.url import DEFAULT_URL, host_port

    try:
        rr.spawn(port=host_port(DEFAULT_URL)[1], connect=False,
                 executable_path=viewer_executable())
    except RuntimeError as exc:    # no viewer executable, or it would not start (no display)
        raise ViewerError(f"cannot open the rerun viewer: {exc}") from exc
    return DEFAULT_URL


def run(args: argparse.Namespace) -> int:
    """twin_node's exit status (2 when the viewer cannot be opened)."""
    from ..ros.node import main  # rclpy and the engine load only for this subcommand

    ros_args = list(args.ros_args)
    if args.rerun_spawn:
        from ..viz.sink import ViewerError  # rerun loads only when a viewer is asked for

        try:
            url = spawn_viewer()
        except ViewerError as exc:
            print(f"sawtooth-twin node: {exc}", file=sys.stderr)
            return 2
        ros_args += ["--ros-args", "-p", f"rerun:={url}"]
    return main([sys.argv[0], *ros_args])
