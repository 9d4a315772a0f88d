"""``sawtooth-twin node``: the twin node (``twin_node``); arguments after it go to ROS."""
from __future__ import annotations

import argparse
import sys


def add_parser(sub) -> None:
    """Register ``node``."""
    p = sub.add_parser("node", help="run the twin node (twin_node)", add_help=False)
    p.add_argument("ros_args", nargs=argparse.REMAINDER)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """twin_node's exit status."""
    from ..ros.node import main  # rclpy and the engine load only for this subcommand

    return main([sys.argv[0], *args.ros_args])
