# SPDX-License-Identifier: MIT
"""The engine: scenes, channel shapes, the numba kernels and the Simulator. It knows nothing of
ROS, recordings or studies (``tests/test_layout.py`` holds it to that)."""
