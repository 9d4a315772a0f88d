"""The ``sawtooth-twin`` command line: one module per subcommand.

Each module registers its subcommand (``add_parser``) and imports what it runs only when it
runs, so that no subcommand pays for another's dependencies: ``sawtooth-twin commander`` loads
no numba, ``simulate`` no rerun, ``figures`` no Dask. A refused scene or an unstable run ends
any subcommand with exit status 2 and one line.
"""
from __future__ import annotations

import argparse
import sys

from ..errors import SceneError, SimulationUnstable
from . import (
    accuracy,
    commander,
    contacts,
    demo,
    figures,
    node,
    recover,
    replay,
    simulate,
    stability,
    sweep,
    verify,
)

SUBCOMMANDS = (simulate, replay, sweep, figures, contacts, stability, accuracy, node, commander,
               verify, recover, demo)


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
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (SceneError, SimulationUnstable) as exc:
        print(f"sawtooth-twin: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 2
