"""Shared fixtures: seeded RNG, scene builders, and per-run environment for ROS and rerun."""
from __future__ import annotations

import copy
import os
from pathlib import Path

import numpy as np
import pytest

# Each test run gets its own DDS domain and stays on this machine; rerun sends no telemetry.
os.environ.setdefault("ROS_DOMAIN_ID", str(100 + os.getpid() % 100))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("RERUN_TELEMETRY_ENABLED", "false")

ROOT = Path(__file__).resolve().parent.parent
R = 0.006
RHO = 7870.0
MASS = RHO * 4.0 / 3.0 * np.pi * R ** 3
TABLE_I = {"k_n": 1.0e4, "gamma_n": 5.0e3, "k_nw": 1.0e4, "gamma_nw": 1.3e4,
           "mu_s": 0.5, "mu_d": 0.4}


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator: every test that draws numbers draws the same ones."""
    return np.random.default_rng(20261213)


def scene_dict(**blocks) -> dict:
    """A minimal scene dict: steel spheres, gear5 at 1e-5 s, plus the given blocks."""
    d = {"seed": 0, "particles": {"radius": R, "density": RHO},
         "integrator": {"method": "gear5", "dt": 1.0e-5}}
    for key, value in blocks.items():
        if key == "particles":
            d["particles"] = {**d["particles"], **value}
        elif key == "integrator":
            d["integrator"] = {**d["integrator"], **value}
        else:
            d[key] = copy.deepcopy(value)
    return d
