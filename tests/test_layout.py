# SPDX-License-Identifier: MIT
"""The package's layout as a map: its import graph has no cycle, the layers depend one way
(engine <- studies; engine, viz <- ros <- recording; cli on top; msg_adapters pure), and an
import inside a function says why it is deferred. Read from the sources with ``ast``, so a
lazily imported dependency counts as much as one at the top of a module."""
from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest
from setuptools import find_packages

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "sawtooth_twin"

# What each layer may import of the package (besides itself and the shared top-level modules:
# errors, checks, resources, the package's __init__).
SHARED = {"sawtooth_twin", "sawtooth_twin.errors", "sawtooth_twin.checks",
          "sawtooth_twin.resources", "sawtooth_twin.dependencies"}
ALLOWED = {
    "engine": set(),
    "viz": set(),     # rerun only: the node streams through it, the replay writes through it
    "studies": {"engine"},
    "ros": {"engine", "viz"},
    "recording": {"engine", "ros", "viz"},
    "cli": {"engine", "ros", "recording", "viz", "studies"},
}  # msg_adapters, a top-level package beside sawtooth_twin, is checked on its own below


def module_name(path: Path, root: Path = PACKAGE) -> str:
    """``sawtooth_twin.a.b`` of ``root/a/b.py`` (``sawtooth_twin.a`` of ``a/__init__.py``)."""
    parts = path.relative_to(root.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(path: Path, modules: set[str], root: Path = PACKAGE
            ) -> list[tuple[str, int, bool]]:
    """(imported package module, line, at module level) for every import of the package in
    ``path``: relative imports resolved, ``from X import name`` counted as X.name when that is
    a module, and the packages a dotted import runs (X's parents) as well, except the
    importer's own parents, which are already loading when it runs."""
    name = module_name(path, root)
    is_package = path.name == "__init__.py"
    own_parents = {".".join(name.split(".")[:k]) for k in range(1, name.count(".") + 1)}
    if is_package:
        own_parents.add(name)
    tree = ast.parse(path.read_text(), filename=str(path))
    in_function = {id(n) for f in ast.walk(tree)
                   if isinstance(f, (ast.FunctionDef, ast.AsyncFunctionDef))
                   for n in ast.walk(f)}
    never_run = {id(n) for f in ast.walk(tree) if isinstance(f, ast.If)
                 and ast.unparse(f.test) in ("TYPE_CHECKING", "typing.TYPE_CHECKING")
                 for n in ast.walk(f)}  # imports for type hints only
    found = []
    for node in ast.walk(tree):
        targets = []
        if id(node) in never_run:
            continue
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".") if is_package else name.split(".")[:-1]
                base = base[:len(base) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            targets = [f"{mod}.{a.name}" if f"{mod}.{a.name}" in modules else mod
                       for a in node.names]
        for t in targets:
            if not t.startswith("sawtooth_twin"):
                continue
            parts = t.split(".")
            for k in range(1, len(parts) + 1):
                m = ".".join(parts[:k])
                if m in modules and m not in own_parents and m != name:
                    found.append((m, node.lineno, id(node) not in in_function))
    return found


def graph(root: Path = PACKAGE, *, module_level_only: bool = False) -> dict[str, set[str]]:
    """module -> the package modules it imports."""
    paths = {module_name(p, root): p for p in root.rglob("*.py")}
    modules = set(paths)
    return {m: {t for t, _, top in imports(p, modules, root) if top or not module_level_only}
            for m, p in paths.items()}


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan's algorithm), each
    sorted: every import cycle lies inside one."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10 * len(edges) + 100))
    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def layer(module: str) -> str:
    """The top-level subpackage of ``sawtooth_twin.<layer>...`` (or the module itself)."""
    parts = module.split(".")
    return ".".join(parts[:2]) if len(parts) > 1 else module


def test_the_package_has_no_import_cycle():
    """Every import counts, at module level or inside a function."""
    found = cycles(graph())
    assert not found, "import cycles among: " + "; ".join(" <-> ".join(c) for c in found)


def test_the_cycle_check_finds_a_cycle(tmp_path):
    """The check above can fail: a package with a -> b -> c -> a (one of them relative, one
    inside a function) is caught, and one without the last edge is not."""
    pkg = tmp_path / "sawtooth_twin"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from .sub import b\n")
    (pkg / "sub" / "b.py").write_text("import sawtooth_twin.sub.c\n")
    (pkg / "sub" / "c.py").write_text("def f():\n    from ..a import x\n")
    assert cycles(graph(pkg)) == [["sawtooth_twin.a", "sawtooth_twin.sub.b",
                                   "sawtooth_twin.sub.c"]]
    assert cycles(graph(pkg, module_level_only=True)) == []
    (pkg / "sub" / "c.py").write_text("x = 1\n")
    assert cycles(graph(pkg)) == []


def test_the_layers_depend_one_way():
    """engine <- studies; engine, viz <- ros <- recording; cli on top; msg_adapters pure."""
    wrong = []
    for module, targets in sorted(graph().items()):
        own = layer(module).removeprefix("sawtooth_twin.")
        if own not in ALLOWED:
            continue  # a shared top-level module: checked below
        for t in sorted(targets):
            other = layer(t).removeprefix("sawtooth_twin.")
            if t not in SHARED and other != own and other not in ALLOWED[own]:
                wrong.append(f"{module} imports {t}")
    assert not wrong, "; ".join(wrong)


def test_msg_adapters_import_nothing_of_the_twin_and_the_engine_no_msg_adapters():
    """msg_adapters only converts arrays and messages; the engine knows no ROS message."""
    pure = [(p, t) for p in (ROOT / "msg_adapters").rglob("*.py")
            for t in imported_names(p) if t.split(".")[0] == "sawtooth_twin"]
    assert not pure, f"msg_adapters imports the twin: {pure}"
    ros_free = [(p, t) for p in (PACKAGE / "engine").rglob("*.py")
                for t in imported_names(p) if t.split(".")[0] in ("msg_adapters", "rclpy")]
    assert not ros_free, f"the engine imports ROS: {ros_free}"
    node_free = [(p, t) for p in (PACKAGE / "viz").rglob("*.py")
                 for t in imported_names(p) if t.split(".")[0] == "rclpy"]
    assert not node_free, f"viz, which the node streams through, imports rclpy: {node_free}"


def imported_names(path: Path) -> list[str]:
    """Every absolute module name ``path`` imports (relative imports stay in its package)."""
    out = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            out += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and not node.level and node.module:
            out.append(node.module)
    return out


def test_shared_modules_import_no_layer():
    for module, targets in sorted(graph().items()):
        if module in SHARED and module != "sawtooth_twin":
            assert targets <= SHARED, f"{module} imports {sorted(targets - SHARED)}"


@pytest.mark.parametrize("folder", ["sawtooth_twin", "bench"])
def test_an_import_inside_a_function_says_why(folder):
    """A deferred import (an optional or heavy dependency) has a comment on its line or on the
    first line above its group of imports."""
    silent = []
    for path in sorted((ROOT / folder).rglob("*.py")):
        text = path.read_text()
        lines = text.splitlines()
        tree = ast.parse(text, filename=str(path))
        for func in ast.walk(tree):
            if not isinstance(func, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            nodes = [n for n in ast.walk(func) if isinstance(n, (ast.Import, ast.ImportFrom))]
            covered = {k for n in nodes for k in range(n.lineno, n.end_lineno + 1)}
            for n in nodes:
                k = n.lineno
                if "#" in lines[k - 1]:
                    continue
                k -= 1
                while k in covered or not lines[k - 1].strip():
                    k -= 1
                if "#" not in lines[k - 1]:
                    silent.append(f"{path.relative_to(ROOT)}:{n.lineno}")
    assert not silent, "imports inside functions without a reason: " + ", ".join(silent)


def test_the_commander_starts_without_the_engine():
    """shaker_commander is a publisher: it loads neither numba nor the engine's scene and
    simulator (the CLI reads only the engine's table of integrator names)."""
    code = ("import sys, sawtooth_twin.ros.commander, sawtooth_twin.cli; "
            "print(sorted(m for m in sys.modules if m == 'numba' or m in "
            "('sawtooth_twin.engine.scene', 'sawtooth_twin.engine.simulator')))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, check=True).stdout
    assert out.strip() == "[]"


def test_every_folder_of_modules_is_an_installed_package():
    """setup.py's find_packages installs only folders with an ``__init__.py``: a folder
    without one would work from the source tree and be missing from an install."""
    installed = set(find_packages(where=ROOT, include=["sawtooth_twin", "sawtooth_twin.*",
                                                       "msg_adapters", "msg_adapters.*"]))
    folders = {module_name(p.parent / "__init__.py", ROOT / top)
               for top in ("sawtooth_twin", "msg_adapters") for p in (ROOT / top).rglob("*.py")}
    assert folders <= installed, sorted(folders - installed)
