# SPDX-License-Identifier: MIT
"""``shaker_commander``: publishes a drive profile on ``shaker/amplitude`` and
``shaker/frequency`` (std_msgs/Float64, reliable), an example of the nodes the twin serves.

Parameters: ``profile`` (a file, or the name of one in config/commands; schema in
``profiles.py``), ``exit_when_done`` (leave once the last command is out), and ROS's own
``use_sim_time``: with it the profile's times are simulated seconds on the twin's /clock
(before its first tick the time is 0, so the commands for t = 0 go out while a twin waits
paused). Commands wait until the shaker topics have a subscriber, so none is lost at start-up.
"""
from __future__ import annotations

import sys

from rcl_interfaces.msg import ParameterDescriptor
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.task import Future

from ..errors import SceneError
from ..resources import find_profile
from .interface import DRIVE_TOPICS, TOPICS
from .main import destroyed_on_error, run
from .profiles import load_profile

# [s of wall time] between looks at the schedule. Wall time, not the node's clock: on sim time
# a timer stands still with the clock, and a twin paused at t = 0 (the demo's start) must still
# get the profile's commands for t = 0 before it plays.
CHECK_PERIOD = 0.005


class ShakerCommander(Node):
    """Publishes the commands of a profile when their time comes; ``finished`` completes after
    the last one."""

    def __init__(self, node_name: str = "shaker_commander", **kwargs) -> None:
        super().__init__(node_name, **kwargs)
        with destroyed_on_error(self):
            self.declare_parameter("profile", "step", ParameterDescriptor(
                description="drive profile file, or the name of one in config/commands",
                read_only=True))
            self.declare_parameter("exit_when_done", False, ParameterDescriptor(
                description="leave once the last command is published", read_only=True))
            path = find_profile(self.get_parameter("profile").value)
            self.commands = load_profile(path)
            self.exit_when_done = self.get_parameter("exit_when_done").value
            self.sent = 0
            self._clock_started = False
            self.finished = Future()
            self.pubs = {name: self.create_publisher(TOPICS[name].type, TOPICS[name].name,
                                                     TOPICS[name].qos)
                         for name in DRIVE_TOPICS}
            self._timer = self.create_timer(CHECK_PERIOD, self._tick,
                                            clock=Clock(clock_type=ClockType.STEADY_TIME))
            self.get_logger().info(f"profile {path}: {len(self.commands)} commands up to "
                                   f"t = {self.commands[-1].time:g} s")

    def _tick(self) -> None:
        if any(p.get_subscription_count() == 0 for p in self.pubs.values()):
            return  # nobody listens yet: a reliable but volatile topic would drop it
        now = self.get_clock().now().nanoseconds * 1e-9
        if now > 0 and not self._clock_started:
            # where this commander joined the clock: a step due before that goes out now
            self._clock_started = True
            self.get_logger().info(f"t = {now:.4f} s: following the clock from here")
        while self.sent < len(self.commands) and self.commands[self.sent].time <= now:
            c = self.commands[self.sent]
            self.pubs[c.name].publish(TOPICS[c.name].type(data=c.value))
            self.get_logger().info(f"t = {now:.4f} s: {c.name} {c.value:g}")
            self.sent += 1
        if self.sent == len(self.commands) and not self.finished.done():
            self.finished.set_result(True)


def main(args: list[str] | None = None) -> int:
    """Console script ``shaker_commander``."""
    return run("shaker_commander", ShakerCommander,
               until_finished=lambda node: node.exit_when_done, args=args, refused=(SceneError,))


if __name__ == "__main__":
    sys.exit(main())
