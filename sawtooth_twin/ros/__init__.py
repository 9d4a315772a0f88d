"""The ROS 2 side: everything that imports rclpy, and the twin's logic it runs.

``interface`` (topics, types, QoS, frames), ``commands`` (what a drive command may ask), ``twin``
(frames of simulated time, no ROS), ``node`` (twin_node), ``commander`` (shaker_commander),
``profiles`` (its YAML drive profiles), ``recorder`` (MCAP in rosbag2's conventions), ``main``
(the programs' main() in Jazzy's shape). Nothing here imports ``studies``, ``recording`` or
``viz``.
"""
