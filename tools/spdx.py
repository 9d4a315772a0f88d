# SPDX-License-Identifier: MIT
"""The license's SPDX line in every source file of the repository:

    .venv/bin/python tools/spdx.py           # list the files without one (exit 1 if any)
    .venv/bin/python tools/spdx.py --write   # add it where it is missing

Source files: Python, shell scripts (``*.sh`` or a shell shebang, ``.ci/run`` among them), YAML
(also RViz's ``.rviz``), the INI, CFG and TOML configurations, Makefiles and XML. The line is
the file's first (``# SPDX-License-Identifier: MIT``), after a shebang if any; in XML (``<!--
... -->``) it follows the XML declaration, which must come first. Not covered: vendored packages
(``vendor/``, which keep their own licenses), hidden folders but ``.ci``, what the build and the
runs make (ignored by git), and formats without comments (JSON, CSV, Markdown).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LICENSE = "MIT"
SKIP = {"vendor", "build", "install", "log", "runs", "__pycache__"}  # and every hidden folder
KEEP = {".ci"}  # the hidden folder that holds sources of ours: CI's entry point
HASH = {".py", ".sh", ".yaml", ".yml", ".rviz", ".ini", ".cfg", ".toml"}


def comment(path: Path) -> str | None:
    """The SPDX line in ``path``'s comment syntax; None for a file that is not a source file."""
    line = f"SPDX-License-Identifier: {LICENSE}"
    if path.suffix == ".xml":
        return f"<!-- {line} -->"
    if path.suffix in HASH or path.name == "Makefile" or _shell_script(path):
        return f"# {line}"
    return None


def _shell_script(path: Path) -> bool:
    if path.suffix:
        return False
    with open(path, "rb") as fh:
        first = fh.readline()
    return first.startswith(b"#!") and (b"sh" in first.split(b"/")[-1])


def source_files(root: Path = ROOT) -> list[Path]:
    """Every source file under ``root`` (see the module docstring)."""
    out = []
    for path in sorted(root.rglob("*")):
        parts = path.relative_to(root).parts
        if any(p in SKIP or (p.startswith(".") and p not in KEEP) or p.endswith(".egg-info")
               for p in parts[:-1]):
            continue
        if path.is_file() and not path.name.startswith(".") and comment(path) is not None:
            out.append(path)
    return out


def _head(lines: list[str], path: Path) -> int:
    """Where the SPDX line goes: after a shebang or an XML declaration."""
    if lines and (lines[0].startswith("#!") or (path.suffix == ".xml"
                                                 and lines[0].startswith("<?xml "))):
        return 1
    return 0


def has_spdx(path: Path) -> bool:
    """The SPDX line stands where it belongs."""
    lines = path.read_text().splitlines()
    at = _head(lines, path)
    return len(lines) > at and lines[at].strip() == comment(path)


def add_spdx(path: Path) -> None:
    """Put the SPDX line where it belongs."""
    lines = path.read_text().splitlines(keepends=True)
    lines.insert(_head(lines, path), comment(path) + "\n")
    path.write_text("".join(lines))


def main() -> int:
    """List the files without the line, or with --write add it."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--write", action="store_true", help="add the line where it is missing")
    args = ap.parse_args()
    missing = [p for p in source_files() if not has_spdx(p)]
    for p in missing:
        if args.write:
            add_spdx(p)
        print(("added to " if args.write else "no SPDX line: ") + str(p.relative_to(ROOT)))
    return 1 if missing and not args.write else 0


if __name__ == "__main__":
    sys.exit(main())
