# SPDX-License-Identifier: MIT
"""Shared fixtures (a seeded RNG) and the environment of every test run: its own DDS domain for
each test process, localhost only, no telemetry. Shared values and the scene builder are in
``support.py``.

``make test`` runs the suite on every core with pytest-xdist, each test file in one worker
(``--dist loadfile``: a file's module fixtures and kernels stay in one process). Every worker
gets a DDS domain of its own, so two workers' nodes never see each other; the kernels' disk
cache is shared (its index updates are locked: ``kernels/jit.py``), so each plan compiles once
for the whole run.
"""
from __future__ import annotations

import os

import numpy as np
import pytest

# The run's domain: ROS_DOMAIN_ID if given, else one from the process id (a pytest process of
# its own, or the xdist controller, whose environment the workers inherit). Worker gwK takes the
# run's domain + 1 + K. Domains stay below 233, the largest Fast DDS maps to ports by default.
WORKER = os.environ.get("PYTEST_XDIST_WORKER")  # gw0, gw1, ... in an xdist worker
if WORKER is None:
    os.environ.setdefault("ROS_DOMAIN_ID", str(100 + 3 * (os.getpid() % 40)))
else:
    os.environ["ROS_DOMAIN_ID"] = str(int(os.environ["ROS_DOMAIN_ID"]) + 1 + int(WORKER[2:]))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("RERUN_TELEMETRY_ENABLED", "false")


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator: every test that draws numbers draws the same ones."""
    return np.random.default_rng(20261213)
