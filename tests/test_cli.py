"""The sawtooth-twin command line."""
import subprocess
import sys

from sawtooth_twin.cli import main

from conftest import ROOT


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
