# SPDX-License-Identifier: MIT
"""Every third-party import of sawtooth_twin and msg_adapters has its dependency: an
``exec_depend`` in package.xml with a rosdep key, or an entry in ``dependencies.OPTIONAL``
(imported through ``require``, which fails in one line), and in both cases a distribution that
requirements.txt pins (directly, or as a requirement of one it pins)."""
from __future__ import annotations

import ast
import importlib.metadata
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from sawtooth_twin.cli import main
from sawtooth_twin.dependencies import OPTIONAL, MissingDependency, require
from tests.support import ROOT

# The rosdep key (rosdistro's rosdep/python.yaml) of each Python module the code imports. A ROS
# package's key is its own name.
PYTHON_KEYS = {
    "numpy": "python3-numpy", "numba": "python3-numba", "scipy": "python3-scipy",
    "yaml": "python3-yaml", "tqdm": "python3-tqdm", "matplotlib": "python3-matplotlib",
    "llvmlite": "python3-numba",       # numba's own backend (Debian's python3-numba needs it)
    "mcap": "mcap-ros2-support", "mcap_ros2": "mcap-ros2-support",   # a pip key: mcap with it
    "zstandard": "mcap-ros2-support",  # mcap's compressors (mcap requires both)
    "lz4": "mcap-ros2-support",
}
VENDORED = {p.name for p in (ROOT / "vendor").iterdir() if (p / "package.xml").exists()}


def third_party_imports(roots=("sawtooth_twin", "msg_adapters")) -> dict[str, set[str]]:
    """Top-level module (or an OPTIONAL dotted one) -> the files importing it."""
    found: dict[str, set[str]] = {}
    for root in roots:
        for path in sorted((ROOT / root).rglob("*.py")):
            for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
                if isinstance(node, ast.Import):
                    names = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and not node.level and node.module:
                    names = [node.module]
                else:
                    continue
                for name in names:
                    top = name.split(".")[0]
                    if top in sys.stdlib_module_names or top in roots:
                        continue
                    key = next((m for m in OPTIONAL if name == m or name.startswith(m + ".")),
                               top)
                    found.setdefault(key, set()).add(str(path.relative_to(ROOT)))
    return found


def exec_depends() -> set[str]:
    return {e.text.strip() for e in ET.parse(ROOT / "package.xml").getroot()
            .iter("exec_depend")}


def pinned() -> set[str]:
    """The distributions requirements.txt pins and everything they require (normalised)."""
    names = {norm(m.group(1)) for line in (ROOT / "requirements.txt").read_text().splitlines()
             if (m := re.match(r"([A-Za-z0-9_.-]+)(\[[^]]*\])?==", line.strip()))}
    todo, seen = list(names), set(names)
    while todo:
        try:
            requires = importlib.metadata.requires(todo.pop()) or []
        except importlib.metadata.PackageNotFoundError:
            continue
        for r in requires:
            dep = norm(re.match(r"[A-Za-z0-9_.-]+", r).group(0))
            if dep not in seen:
                seen.add(dep)
                todo.append(dep)
    return seen


def norm(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def is_ros_package(module: str) -> bool:
    """A ROS package installed into the venv (its package.xml under share/), or vendored."""
    return (Path(sys.prefix) / "share" / module / "package.xml").exists() or module in VENDORED


def test_every_import_has_an_exec_depend_or_is_optional():
    deps = exec_depends()
    missing = []
    for module, files in sorted(third_party_imports().items()):
        if module in OPTIONAL:
            continue
        key = module if is_ros_package(module) else PYTHON_KEYS.get(module)
        if key is None or key not in deps:
            missing.append(f"{module} (imported by {', '.join(sorted(files))}): "
                           + (f"no exec_depend {key}" if key else
                              "no rosdep key known: add its exec_depend to package.xml and "
                              "its key to PYTHON_KEYS, or make it optional "
                              "(dependencies.OPTIONAL)"))
    assert not missing, "\n".join(missing)


def test_every_import_is_pinned_in_requirements():
    pins = pinned()
    dists = importlib.metadata.packages_distributions()
    missing = []
    for m, files in sorted(third_party_imports().items()):
        provided_by = OPTIONAL[m].distributions if m in OPTIONAL else dists.get(m, ())
        if m not in VENDORED and not any(norm(d) in pins for d in provided_by):
            missing.append(f"{m} (imported by {', '.join(sorted(files))})")
    assert not missing, "not pinned by requirements.txt: " + "; ".join(missing)


def test_the_import_check_finds_a_new_import(tmp_path, monkeypatch):
    """The check can fail: a module importing a package without an entry is reported."""
    pkg = tmp_path / "sawtooth_twin"
    pkg.mkdir()
    (pkg / "new.py").write_text("import numpy\nimport requests\nfrom rerun import blueprint\n")
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    found = third_party_imports(("sawtooth_twin",))
    assert set(found) == {"numpy", "requests", "rerun"}
    assert "requests" not in PYTHON_KEYS and not is_ros_package("requests")


@pytest.mark.parametrize("module", OPTIONAL)
def test_a_missing_optional_package_is_one_line_naming_it_and_its_use(module, monkeypatch):
    monkeypatch.setitem(sys.modules, module, None)  # import of it raises ImportError
    with pytest.raises(MissingDependency) as err:
        require(module)
    text = str(err.value)
    assert "\n" not in text and OPTIONAL[module].needed_by in text
    assert all(d in text for d in OPTIONAL[module].distributions)


def test_replay_without_rerun_exits_2_in_one_line(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "rerun", None)
    assert main(["replay", str(tmp_path / "run.mcap")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "rerun-sdk" in err and "replay" in err


def test_sweeps_without_dask_exit_2_in_one_line(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    assert main(["sweep", "example", "--out", str(tmp_path / "x.csv"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "dask and distributed" in err
