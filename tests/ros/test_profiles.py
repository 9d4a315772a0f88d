# SPDX-License-Identifier: MIT
"""Drive profiles of the shaker commander: the shipped files and every refusal."""
import pytest

from sawtooth_twin.resources import find_profile
from sawtooth_twin.ros.profiles import Command, ProfileError, load_profile, parse_profile


def test_shipped_profiles():
    assert load_profile(find_profile("constant")) == [Command(0.0, "amplitude", 0.0075),
                                                      Command(0.0, "frequency", 5.0)]
    assert load_profile(find_profile("step")) == [
        Command(0.0, "amplitude", 0.0075), Command(0.0, "frequency", 5.0),
        Command(4.0, "amplitude", 0.01), Command(8.0, "amplitude", 0.0)]
    sweep = load_profile(find_profile("sweep"))
    amplitudes = [c for c in sweep if c.name == "amplitude"]
    # 2 to 15 mm in 1 mm steps, one a second, at a held 6.4 Hz
    assert [c.time for c in amplitudes] == pytest.approx(range(14))
    assert [c.value for c in amplitudes] == pytest.approx([0.001 * k for k in range(2, 16)])
    assert [c for c in sweep if c.name == "frequency"] == [Command(0.0, "frequency", 6.4)]


@pytest.mark.parametrize("data,words", [
    ({"type": "ramp"}, "allowed: constant, step, sweep"),
    ({"type": "constant", "amplitude": 0.01}, "missing frequency"),
    ({"type": "constant", "amplitude": 0.01, "frequency": 5, "phase": 0}, "unknown key 'phase'; allowed keys: type, amplitude, frequency"),
    ({"type": "constant", "amplitude": float("nan"), "frequency": 5}, "amplitude"),
    ({"type": "constant", "amplitude": 1.5, "frequency": 5}, "[0, 1]"),
    ({"type": "step", "steps": []}, "non-empty list"),
    ({"type": "step", "steps": [{"time": 1.0}]}, "neither amplitude nor frequency"),
    ({"type": "step", "steps": [{"time": -1.0, "amplitude": 0.0}]}, "steps[0].time"),
    ({"type": "sweep", "parameter": "phase", "start": 0, "stop": 1, "steps": 3, "duration": 1},
     "parameter = 'phase'"),
    ({"type": "sweep", "parameter": "amplitude", "start": 0.0, "stop": 0.01, "steps": 3,
      "duration": 1.0}, "needs the held frequency"),
    ({"type": "sweep", "parameter": "amplitude", "start": 0.0, "stop": 0.01, "steps": 1,
      "duration": 1.0, "frequency": 5.0}, "steps = 1"),
    ({"type": "sweep", "parameter": "frequency", "start": 1.0, "stop": 500.0, "steps": 3,
      "duration": 1.0, "amplitude": 0.001}, "stop"),
])
def test_bad_profiles_are_refused_naming_what_is_wrong(data, words):
    with pytest.raises(ProfileError) as err:
        parse_profile(data, source="p.yaml")
    assert words in str(err.value)
