# SPDX-License-Identifier: MIT
"""The documentation's map: every repository path that README.md and the Markdown under docs/
(and config/) name exists, and the README's interface tables are the code's."""
from __future__ import annotations

import importlib.util
import itertools
import re
from pathlib import Path

from tests.support import ROOT

DOCS = sorted([ROOT / "README.md", *(ROOT / "docs").rglob("*.md"),
               *(ROOT / "config").rglob("*.md")])
# What a path ends with (a file of the repository's kinds), or where it starts (a folder of it).
EXTENSIONS = ("py", "md", "yaml", "yml", "csv", "png", "json", "txt", "xml", "rviz", "toml",
              "cfg", "ini", "lock", "msg")  # not mcap, rrd: recordings are never in the tree
TOP = {p.name for p in ROOT.iterdir() if not p.name.startswith(".")}
TOKEN = re.compile(r"`([^`\s]+)`|\]\(([^)\s]+)\)|(?<![\w/.`-])([\w./-]+\.(?:%s))(?![\w/`])"
                   % "|".join(EXTENSIONS))
# Not paths of the repository: outputs of the commands (runs/, a user's own files), the install
# and workspace trees of a ROS build (share/, src/), placeholders, a Python example's ROS message
# modules (`from geometry_msgs.msg import ...`).
NOT_OURS = re.compile(r"^(\.\w+$|runs/|share/|src/|/|~|\$|https?:|rerun|\w+_(msgs|interfaces)\.msg$|"
                      r".*(\*|XXXX|<|>|\.\.\.))")


def braces(token: str) -> list[str]:
    """``a.{md,csv}`` -> a.md, a.csv (the docs' shorthand for files side by side)."""
    m = re.search(r"\{([^}]*)\}", token)
    if not m:
        return [token]
    return list(itertools.chain.from_iterable(
        braces(token[:m.start()] + alt + token[m.end():]) for alt in m.group(1).split(",")))


def named_paths(text: str) -> list[str]:
    """The repository paths a Markdown text names: in backticks or links, or bare with a
    file extension."""
    out = []
    for m in TOKEN.finditer(text):
        token = next(g for g in m.groups() if g)
        token = token.split("#")[0].rstrip(".,;:")
        if not token or NOT_OURS.match(token) or "://" in token:
            continue
        first = token.split("/")[0]
        is_path = (token.rsplit(".", 1)[-1] in EXTENSIONS
                   or first in TOP or first in ("..", ".") or token.endswith("/"))
        if is_path:
            out += braces(token)
    return out


def exists(doc: Path, path: str) -> bool:
    """A path from the repository root, from the document's folder, inside the package (the
    docs name the layers' modules as ``engine/...``, ``ros/...``), or a launch file by its name
    (as ``ros2 launch sawtooth_twin NAME`` takes it)."""
    for base in (ROOT, doc.parent, ROOT / "sawtooth_twin", ROOT / "launch"):
        candidate = (base / path).resolve()
        if candidate.is_relative_to(ROOT) and candidate.exists():
            return True
    return False


def test_every_path_the_docs_name_exists():
    missing = [f"{doc.relative_to(ROOT)}: {p}" for doc in DOCS
               for p in named_paths(doc.read_text()) if not exists(doc, p)]
    assert not missing, "paths that do not exist:\n" + "\n".join(missing)


def test_the_path_check_finds_a_missing_path(tmp_path):
    """The check can fail: a path in backticks, a link and a bare file name that do not exist
    are found; topics, message types and placeholders are not taken for paths."""
    doc = tmp_path / "doc.md"
    text = ("see `engine/gone.py`, [the report](reports/accuracy.md) and summary_old.csv; "
            "topics `particles/cloud`, `std_msgs/Float64`, `runs/twin-*.mcap`, `~/reset`")
    assert named_paths(text) == ["engine/gone.py", "reports/accuracy.md", "summary_old.csv"]
    assert not any(exists(doc, p) for p in named_paths(text))
    assert exists(doc, "engine/scene.py") and exists(doc, "docs/reproduction/")
    assert named_paths("`docs/benchmarks/lammps.{md,csv}`") == ["docs/benchmarks/lammps.md",
                                                                "docs/benchmarks/lammps.csv"]


def interface_tables():
    """tools/interface_tables.py as a module (tools/ is not a package)."""
    spec = importlib.util.spec_from_file_location("interface_tables",
                                                  ROOT / "tools" / "interface_tables.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_readmes_interface_tables_are_the_codes():
    """README.md's parameter, topic and service tables are what tools/interface_tables.py
    makes of PARAMETERS, TOPICS and SERVICES now (rerun it with --write after a change)."""
    tool = interface_tables()
    assert tool.readme_block((ROOT / "README.md").read_text()) == tool.generated_block(), (
        "README.md's interface tables are stale: .venv/bin/python tools/interface_tables.py "
        "--write")


def test_the_interface_tables_follow_a_change_of_the_code(monkeypatch):
    """The check can fail: a parameter added to the table changes the generated block."""
    from sawtooth_twin.ros import parameters

    tool = interface_tables()
    before = tool.generated_block()
    monkeypatch.setitem(parameters.PARAMETERS, "new_one", parameters.Param(1.0, "a new one"))
    assert "`new_one`" in tool.generated_block() != before
