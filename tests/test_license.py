# SPDX-License-Identifier: MIT
"""The license is real: LICENSE holds the MIT text that package.xml and setup.py name, and every
source file carries its SPDX line (tools/spdx.py --write adds any missing one)."""
from __future__ import annotations

import ast
import importlib.util
import xml.etree.ElementTree as ET

from tests.support import ROOT


def spdx_tool():
    """tools/spdx.py as a module (tools/ is not a package)."""
    spec = importlib.util.spec_from_file_location("spdx", ROOT / "tools" / "spdx.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_license_package_xml_and_setup_name_the_same_license():
    text = (ROOT / "LICENSE").read_text()
    assert text.startswith("MIT License") and "Permission is hereby granted" in text
    assert ET.parse(ROOT / "package.xml").getroot().findtext("license") == "MIT"
    setup = ast.parse((ROOT / "setup.py").read_text())
    licence = [k.value.value for c in ast.walk(setup) if isinstance(c, ast.Call)
               for k in c.keywords if k.arg == "license"]
    assert licence == ["MIT"] == [spdx_tool().LICENSE]


def test_every_source_file_carries_the_spdx_line():
    tool = spdx_tool()
    files = tool.source_files()
    assert {"Makefile", "package.xml", "setup.py", "config/twin.rviz",
            "launch/twin.launch.py"} <= {str(p.relative_to(ROOT)) for p in files}
    missing = [str(p.relative_to(ROOT)) for p in files if not tool.has_spdx(p)]
    assert not missing, ("without the SPDX line (.venv/bin/python tools/spdx.py --write): "
                         + ", ".join(missing))


def test_the_spdx_check_finds_a_file_without_it_and_the_tool_adds_it(tmp_path):
    """The check can fail, and --write puts the line where it belongs: first, after a shebang,
    or after the XML declaration; vendored files and data are not source files."""
    tool = spdx_tool()
    (tmp_path / "a.py").write_text('"""A module."""\n')
    (tmp_path / "run").write_text("#!/usr/bin/env bash\necho hi\n")
    (tmp_path / "p.xml").write_text('<?xml version="1.0"?>\n<package/>\n')
    (tmp_path / "vendor" / "x").mkdir(parents=True)
    (tmp_path / "vendor" / "x" / "b.py").write_text("")
    (tmp_path / "data.json").write_text("{}")
    files = tool.source_files(tmp_path)
    assert [p.name for p in files] == ["a.py", "p.xml", "run"]
    assert not any(tool.has_spdx(p) for p in files)
    for p in files:
        tool.add_spdx(p)
    assert all(tool.has_spdx(p) for p in files)
    assert (tmp_path / "run").read_text().splitlines()[:2] == [
        "#!/usr/bin/env bash", "# SPDX-License-Identifier: MIT"]
    assert (tmp_path / "p.xml").read_text().splitlines()[1] == (
        "<!-- SPDX-License-Identifier: MIT -->")
