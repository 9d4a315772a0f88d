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


def pytest_collection_finish(session: pytest.Session) -> None:
    """Start the kernel compiles that can run beside the tests, on the core they leave free
    (most tests wait on one process): test_plan.py's fresh compiles (tests/engine/plan_asm.py),
    if its comparisons are to run, and with a cold numba cache the cached kernels the collected
    tests will need (tests/kernel_prefetch.py)."""
    if session.config.option.collectonly:
        return
    from tests import kernel_prefetch

    session.config.kernel_prefetch = kernel_prefetch.start(
        [item.path.relative_to(session.config.rootpath).as_posix() for item in session.items])
    if any(item.path.name == "test_plan.py"
           and item.originalname == "test_absent_block_is_absent_code" for item in session.items):
        from tests.engine.test_plan import PlanAsm

        session.config.plan_asm = PlanAsm()


def pytest_unconfigure(config: pytest.Config) -> None:
    child = getattr(config, "plan_asm", None)
    if child is not None:
        child.stop()
    prefetch = getattr(config, "kernel_prefetch", None)
    if prefetch is not None:
        prefetch.kill()
        prefetch.wait()
