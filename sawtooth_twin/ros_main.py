"""The ``main()`` of the package's ROS 2 programs, in Jazzy's shape: ``rclpy.init()``, spin,
``KeyboardInterrupt``/``ExternalShutdownException`` end it quietly, ``finally`` destroys the
node and shuts rclpy down (``with rclpy.init()`` is newer than Jazzy)."""
from __future__ import annotations

import sys
from typing import Callable

import rclpy
from rclpy.executors import ExternalShutdownException


def run(program: str, make_node: Callable[[], rclpy.node.Node], *,
        until_finished: Callable[[rclpy.node.Node], bool], args: list[str] | None,
        refused: tuple[type[Exception], ...]) -> int:
    """Create and spin one node; exit status 0, or 2 (one line on stderr) when creating it
    raises one of ``refused``. With ``until_finished(node)`` true the spin ends when the node's
    ``finished`` future completes, else at shutdown."""
    rclpy.init(args=args)
    node = None
    try:
        node = make_node()
        if until_finished(node):
            rclpy.spin_until_future_complete(node, node.finished)
        else:
            rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except refused as exc:
        print(f"{program}: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 2
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
