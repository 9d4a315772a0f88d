# SPDX-License-Identifier: MIT
"""Fixtures of the tests on a real ROS 2 graph."""
import pytest
import rclpy
from rclpy.context import Context


@pytest.fixture(scope="module")
def context():
    """An rclpy context of the test module's own, shut down after its last test."""
    ctx = Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.try_shutdown(context=ctx)
