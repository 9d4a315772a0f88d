# SPDX-License-Identifier: MIT
"""``sawtooth-twin contacts``: e(v) and contact durations of a scene's contact laws (the table
is ``studies/contacts.py``)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import SceneError


def add_parser(sub) -> None:
    """Register ``contacts``."""
    con = sub.add_parser("contacts", help="tabulate e and the contact duration of a head-on "
                                          "collision at 0.02-1 m/s for the scene's contacts")
    con.add_argument("scene", help="scene file, or the name of one in config/scenes")
    con.add_argument("--png", help="also plot e(v) and the duration against v to this PNG")
    con.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """0, or 2 (SceneError) for a scene without contact blocks."""
    # the scene loader (numba, scipy) loads only for the subcommands that need it
    from ..engine.scene import Scene
    from ..resources import find_scene
    from ..studies import contacts

    path = find_scene(args.scene)
    kinds = contacts.contact_kinds(Scene.from_yaml(path))
    if not kinds:
        raise SceneError(f"{path} has no contacts block (contacts.particle, contacts.wall): "
                         "nothing to tabulate")
    print(f"scene {path}: head-on collisions of the clamped contact law (scipy reference)")
    print()
    print("\n".join(contacts.table_lines(kinds)))
    if args.png:
        png = contacts.plot(kinds, Path(args.png), title=f"contacts of {Path(path).name}")
        print(f"written {png}")
    sys.stdout.flush()
    return 0
