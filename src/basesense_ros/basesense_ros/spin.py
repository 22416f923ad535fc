"""The ``main`` every basesense node shares: init, build the node, spin, stop cleanly.

A start-up problem the user can fix (a bad parameter, a missing file, a parameter the node does not
declare: :func:`basesense_ros.params.refuse_undeclared`) is printed as one line and exits with status 2; Ctrl-C (SIGINT) and SIGTERM stop the node cleanly with status 0.
"""
from __future__ import annotations

import sys
from typing import Callable

import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

from basesense_ros.params import UnknownParameterError, refuse_undeclared


def _spin(node: Node, executor: SingleThreadedExecutor) -> None:
    """``executor.spin()`` with each wait bounded to 0.1 s. A process blocked in an unbounded wait
    can miss the wake-up of rclpy's signal handling (seen: a plain rclpy.spin relay still waiting
    minutes after SIGTERM, main thread in rcl_wait without timeout, rclpy's signal thread idle; a
    second SIGTERM ended it), so the context's state is checked at least every 0.1 s."""
    while node.context.ok():
        executor.spin_once(timeout_sec=0.1)


def main(name: str, make_node: Callable[[], Node], argv=None,
         spin: Callable[[Node, SingleThreadedExecutor], None] | None = None,
         close: Callable[[Node], None] | None = None) -> int:
    """Run ``make_node()`` until shutdown; ``spin(node, executor)`` replaces ``executor.spin()``."""
    rclpy.init(args=argv if argv is not None else sys.argv)
    node = None
    try:
        node = make_node()
        refuse_undeclared(node)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        (spin or _spin)(node, executor)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # SIGINT arriving inside a take: rclpy has shut the context down first; a clean stop
        if node is None or node.context.ok():
            raise
    except UnknownParameterError:
        return 2  # the node has logged the ERROR line
    except (ValueError, FileNotFoundError, ParameterException) as err:
        print(f"{name}: {err}", file=sys.stderr)
        return 2
    finally:
        if node is not None:
            if close is not None:
                close(node)
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return 0
