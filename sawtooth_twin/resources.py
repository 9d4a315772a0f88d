# SPDX-License-Identifier: MIT
"""Config files: where the installed package finds them (``config/``: scenes, drive profiles,
sweeps, node parameters), and how their YAML is read (YAML 1.2 numbers)."""
from __future__ import annotations

import re
import sys
from pathlib import Path
from typing import Any

import yaml

from .errors import SceneError

PACKAGE = "sawtooth_twin"


class YamlLoader(yaml.SafeLoader):
    """PyYAML follows YAML 1.1, where ``1.0e4`` and ``1e+4`` are strings; accept YAML 1.2 floats."""


YamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?(?:[eE][-+]?[0-9]+)?
                   |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                   |[-+]?\.(?:inf|Inf|INF)
                   |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."),
)


def load_yaml(text: str, *, source: str) -> Any:
    """Parse YAML text with :class:`YamlLoader`; SceneError naming ``source`` if invalid. An
    empty document gives {}."""
    try:
        data = yaml.load(text, Loader=YamlLoader)
    except yaml.YAMLError as exc:
        raise SceneError(f"{source}: not valid YAML: {exc}") from exc
    return data if data is not None else {}


def config_dirs() -> list[Path]:
    """Candidate ``config/`` folders: the source checkout's, then the installed share folder
    (``<prefix>/share/sawtooth_twin/config``, as ``setup.py`` installs it for ament)."""
    dirs = [Path(__file__).resolve().parent.parent / "config",
            Path(sys.prefix) / "share" / PACKAGE / "config"]
    try:  # optional: only an ament install has the index (a venv install has share/ above)
        from ament_index_python.packages import get_package_share_directory
        dirs.append(Path(get_package_share_directory(PACKAGE)) / "config")
    except Exception:  # not installed through ament: the other folders suffice
        pass
    return [d for d in dirs if d.is_dir()]


def find_config(name_or_path: str | Path, folder: str, what: str) -> Path:
    """A config file: an existing path, or the name (with or without .yaml) of a file in
    ``config/<folder>``; SceneError listing the named ones otherwise."""
    path = Path(name_or_path)
    if path.is_file():
        return path
    stem = path.name[:-5] if path.name.endswith(".yaml") else path.name
    for d in config_dirs():
        candidate = d / folder / f"{stem}.yaml"
        if candidate.is_file():
            return candidate
    known = sorted({p.stem for d in config_dirs() for p in (d / folder).glob("*.yaml")})
    raise SceneError(f"no {what} {str(name_or_path)!r}: not a file, and not one of the named "
                     f"{what}s {', '.join(known) or '(none installed)'}")


def find_scene(name_or_path: str | Path) -> Path:
    """A scene file: a path, or the name of a file in ``config/scenes``."""
    return find_config(name_or_path, "scenes", "scene")


def find_profile(name_or_path: str | Path) -> Path:
    """A drive-command profile: a path, or the name of a file in ``config/commands``."""
    return find_config(name_or_path, "commands", "profile")
