"""Pure conversions between engine arrays and ROS 2 messages (filled in with the node).

Knows nothing of the node and nothing of numba: functions from numpy arrays to message objects
and back, usable without a running ROS graph.
"""
