# SPDX-License-Identifier: MIT
"""``sawtooth-twin picture``: a recorded frame drawn to scale, read from the recording alone."""
from __future__ import annotations

import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.image import imread

from sawtooth_twin.cli import main
from sawtooth_twin.recording.picture import TRACER_COLOUR, draw_frame
from sawtooth_twin.recording.reader import RecordingError
from tests.recording.test_replay import DRIFT, DT, FRAMES, T0, TRACER_IDS, N, write_mcap


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    path = tmp_path_factory.mktemp("picture") / "run.mcap"
    write_mcap(path, namespaces=("",))  # the root namespace, as the node's metadata says
    return path


def coloured(png, colour: str) -> int:
    """Pixels of ``png`` within a few levels of ``colour``."""
    rgb = imread(png)[..., :3]
    return int((np.abs(rgb - np.array(to_rgb(colour))).max(axis=-1) < 0.02).sum())


def test_the_last_frame_by_default_with_its_drift_and_tracers(recording, tmp_path):
    pic = draw_frame(recording, tmp_path / "last.png")
    last = T0 + (FRAMES - 1) * DT
    assert pic.time == pytest.approx(last * 1e-9)
    assert (pic.spheres, pic.tracers) == (N, len(TRACER_IDS))
    assert pic.drift == DRIFT[last]
    assert coloured(pic.png, TRACER_COLOUR) > 100  # the tracers are drawn in their colour


def test_the_frame_at_or_before_a_time(recording, tmp_path):
    pic = draw_frame(recording, tmp_path / "early.png", at=(T0 + 1.5 * DT) * 1e-9)
    assert pic.time == pytest.approx((T0 + DT) * 1e-9)
    assert pic.drift == DRIFT[T0 + DT]


def test_nothing_to_draw_is_one_line_and_exit_2(recording, tmp_path, capsys):
    with pytest.raises(RecordingError, match="nothing to draw"):
        draw_frame(recording, tmp_path / "none.png", at=0.5)
    assert main(["picture", str(recording), "--png", str(tmp_path / "no" / "x.png")]) == 2
    assert "no directory" in capsys.readouterr().err
    assert main(["picture", str(recording), "--png", str(tmp_path / "ok.png")]) == 0
    assert (tmp_path / "ok.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_recording_without_the_twins_radius_is_refused_in_one_line(tmp_path):
    path = tmp_path / "foreign.mcap"
    write_mcap(path, namespaces=("",), metadata=False)
    with pytest.raises(RecordingError, match="no 'sawtooth_twin' metadata"):
        draw_frame(path, tmp_path / "x.png")
