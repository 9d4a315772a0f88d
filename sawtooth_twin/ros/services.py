# SPDX-License-Identifier: MIT
"""The twin node's services (``interface.SERVICES``): each request type mapped onto one of the
node's operations, which does the work and returns the message the response carries. Adding a
service is one entry in ``SERVICES``, an adapter here for a new request type, and the node's
operation."""
from __future__ import annotations

from typing import Callable, Mapping

from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node
from std_srvs.srv import SetBool, Trigger

from .interface import SERVICES


def trigger(action: Callable[[], str]) -> Callable:
    """A std_srvs/Trigger handler: ``action()`` (success, its message)."""
    def handle(request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        response.message = action()
        response.success = True
        return response
    return handle


def set_bool(action: Callable[[bool], str]) -> Callable:
    """A std_srvs/SetBool handler: ``action(request.data)`` (success, its message)."""
    def handle(request: SetBool.Request, response: SetBool.Response) -> SetBool.Response:
        response.message = action(bool(request.data))
        response.success = True
        return response
    return handle


def create_services(node: Node, handlers: Mapping[str, Callable]) -> None:
    """Every service of SERVICES on ``node`` (which holds them), served by ``handlers[key]``,
    in a reentrant callback group: a lockstep request (step_simulation) waits for the node's
    stepping timer, which runs in the node's default group, while the others answer."""
    group = ReentrantCallbackGroup()
    for key, s in SERVICES.items():
        node.create_service(s.type, s.name, handlers[key], callback_group=group)
