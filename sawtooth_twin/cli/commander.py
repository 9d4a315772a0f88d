# SPDX-License-Identifier: MIT
"""``sawtooth-twin commander``: a shaker_commander node; arguments after it go to ROS."""
from __future__ import annotations

import argparse
import sys


def add_parser(sub) -> None:
    """Register ``commander``."""
    p = sub.add_parser("commander", help="run a shaker_commander node", add_help=False)
    p.add_argument("ros_args", nargs=argparse.REMAINDER)  # see cli.ROS_PROGRAMS
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """shaker_commander's exit status."""
    from ..ros.commander import main  # rclpy loads only for this subcommand (numba never)

    return main([sys.argv[0], *args.ros_args])
