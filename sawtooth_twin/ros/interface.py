"""The QoS profiles of the twin's topics, chosen per topic (shared by the twin and commander).

Poses and clouds use ROS's sensor-data profile (best effort, keep last 5): a late frame is worth
less than the next. Commands are reliable, so none is lost. The channel markers are reliable and
transient local: they are published once, and a viewer that starts later still gets them.
"""
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy,
                       qos_profile_sensor_data)

STREAM = qos_profile_sensor_data
COMMAND = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                     history=HistoryPolicy.KEEP_LAST)
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL, history=HistoryPolicy.KEEP_LAST)
# /clock: reliable keep-last-1 serves both reliable and best-effort (rclpy's time source) readers
CLOCK = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                   history=HistoryPolicy.KEEP_LAST)
STATUS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                    history=HistoryPolicy.KEEP_LAST)
