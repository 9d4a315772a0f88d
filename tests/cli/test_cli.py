# SPDX-License-Identifier: MIT
"""The sawtooth-twin command line."""
import math
import subprocess
import sys

import pytest

from sawtooth_twin.cli import main
from tests.support import ROOT


def test_simulate_prints_observables(capsys):
    assert main(["simulate", "--scene", "standard", "--duration", "0.3", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "drift velocity v_y" in out and "x real time" in out and "126" in out


def test_bad_scene_is_a_clear_error_not_a_traceback(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("particles: {radius: -1, density: 7870, fill: 0.5}\n")
    assert main(["simulate", "--scene", str(bad), "--duration", "0.1", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "SceneError" in err and "particles.radius" in err
    assert main(["simulate", "--scene", "no_such_scene", "--quiet"]) == 2
    assert "standard" in capsys.readouterr().err  # lists the known scenes


def test_console_script_runs():
    proc = subprocess.run([sys.executable, "-m", "sawtooth_twin.cli", "simulate", "--duration",
                           "0.05", "--quiet"], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "drift velocity" in proc.stdout


def test_contacts_tabulates_both_kinds_and_plots(tmp_path, capsys):
    """The restitution example's table gives back its own e at its at_speed, m_eff = m/2 and m
    go to the right kinds (the undamped duration column is Hertz's closed form), and the PNG
    is written."""
    png = tmp_path / "c.png"
    example = ROOT / "docs" / "contacts" / "restitution_example.yaml"
    assert main(["contacts", str(example), "--png", str(png)]) == 0
    out = capsys.readouterr().out
    rows = {}
    kind = None
    for line in out.splitlines():
        if line.startswith(("sphere-sphere:", "sphere-wall:")):
            kind = line.split(":")[0]
        elif line.startswith("| 0.1 |") and kind:
            rows[kind] = [float(c) for c in line.strip("|").split("|")]
    assert rows["sphere-sphere"][1] == 0.9 and rows["sphere-wall"][1] == 0.65
    mass = 7870.0 * 4 / 3 * math.pi * 0.006 ** 3
    for k, m_eff in (("sphere-sphere", mass / 2), ("sphere-wall", mass)):
        hertz = 2.9433 * (5 * m_eff / (4 * 1e4 / math.sqrt(0.012))) ** 0.4 * 0.1 ** -0.2
        assert rows[k][3] == pytest.approx(1e3 * hertz, abs=1e-3)
        assert rows[k][2] > rows[k][3]  # damping lengthens the clamped contact
    assert "solved from restitution e = 0.9 at 0.1 m/s" in out
    assert png.stat().st_size > 10_000
    bare = tmp_path / "bare.yaml"
    bare.write_text("particles: {radius: 0.006, density: 7870, positions: [[0, 0]]}\n")
    assert main(["contacts", str(bare)]) == 2
    assert "no contacts block" in capsys.readouterr().err


@pytest.mark.ros
def test_node_passes_every_argument_to_ros():
    """``sawtooth-twin node --ros-args ...`` reaches the node (argparse once took --ros-args
    for an option of its own and refused it)."""
    proc = subprocess.run([sys.executable, "-m", "sawtooth_twin.cli", "node", "--ros-args",
                           "-r", "__ns:=/cli", "-p", "duration:=0.1", "-p",
                           "real_time_factor:=0"], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "[cli.sawtooth_twin]: duration 0.1 s reached" in proc.stderr
