# SPDX-License-Identifier: MIT
"""Rerun: ``sink`` logs decoded frames (spheres, walls, series, diagnostics) to a rerun
recording, ``replay`` feeds it from an MCAP recording."""
