# SPDX-License-Identifier: MIT
"""The ``sawtooth-twin`` command line: one module per subcommand.

Each module registers its subcommand (``add_parser``) and imports what it runs only when it
runs, so that no subcommand pays for another's dependencies: ``sawtooth-twin commander`` loads
no numba, ``simulate`` no rerun, ``figures`` no Dask. A refused scene or an unstable run ends
any subcommand with exit status 2 and one line.
"""
from __future__ import annotations

import argparse
import sys

from ..dependencies import MissingDependency
from ..errors import SceneError, SimulationUnstable
from . import (
    accuracy,
    commander,
    compile,
    contacts,
    demo,
    figures,
    node,
    picture,
    recover,
    replay,
    simulate,
    stability,
    sweep,
    verify,
)

SUBCOMMANDS = (simulate, replay, picture, sweep, figures, contacts, stability, accuracy, node,
               commander, verify, recover, demo, compile)
ROS_PROGRAMS = {"node": node.run, "commander": commander.run}
"""Subcommands whose arguments all go to ROS (``--ros-args ...``), not through argparse, which
would take ``--ros-args`` for an option of its own."""


def build_parser() -> argparse.ArgumentParser:
    """The parser of every subcommand (in the order of ``--help``)."""
    parser = argparse.ArgumentParser(prog="sawtooth-twin",
                                     description="Digital twin of a shaken sawtooth channel.")
    sub = parser.add_subparsers(dest="command", required=True)
    for module in SUBCOMMANDS:
        module.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Console script ``sawtooth-twin``: the subcommand's exit status."""
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] and argv[0] in ROS_PROGRAMS:
        args = argparse.Namespace(command=argv[0], ros_args=argv[1:], func=ROS_PROGRAMS[argv[0]])
    else:
        args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (SceneError, SimulationUnstable, MissingDependency) as exc:
        print(f"sawtooth-twin: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 2
