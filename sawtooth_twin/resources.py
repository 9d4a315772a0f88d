"""Where the installed package finds its data (scenes, parameters)."""
from __future__ import annotations

import sys
from pathlib import Path

from .errors import SceneError

PACKAGE = "sawtooth_twin"


def config_dirs() -> list[Path]:
    """Candidate ``config/`` folders: the source checkout's, then the installed share folder
    (``<prefix>/share/sawtooth_twin/config``, as ``setup.py`` installs it for ament)."""
    dirs = [Path(__file__).resolve().parent.parent / "config",
            Path(sys.prefix) / "share" / PACKAGE / "config"]
    try:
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
