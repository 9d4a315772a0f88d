# SPDX-License-Identifier: MIT
"""The ROS 2 side: everything that imports rclpy, and the twin's logic it runs.

``interface`` (topics, types, QoS, frames, services), ``commands`` (what a drive command may
ask), ``twin`` (frames of simulated time, no ROS), ``node`` (twin_node, a thin Node over its
parts: ``parameters``, ``outputs``, ``diagnostics``, ``pacing``, ``services``), ``commander``
(shaker_commander), ``profiles`` (its YAML drive profiles), ``recorder`` (MCAP in rosbag2's
conventions), ``main`` (the programs' main() in Jazzy's shape). Nothing here imports
``studies`` or ``recording``; of ``viz`` the node uses the rerun URL check and, only when it
streams, the live stream (``tests/test_layout.py`` holds the layers to that).
"""
