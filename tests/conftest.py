"""Shared fixtures (a seeded RNG) and the environment of every test run (its own DDS domain,
no telemetry). Shared values and the scene builder are in ``support.py``."""
from __future__ import annotations

import os

import numpy as np
import pytest

# Each test run gets its own DDS domain and stays on this machine; rerun sends no telemetry.
os.environ.setdefault("ROS_DOMAIN_ID", str(100 + os.getpid() % 100))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("RERUN_TELEMETRY_ENABLED", "false")


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator: every test that draws numbers draws the same ones."""
    return np.random.default_rng(20261213)
