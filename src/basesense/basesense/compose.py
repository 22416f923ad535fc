"""Several basesense nodes in one process, on one executor (a graph's ``process:`` group).

``basesense launch`` runs each ``process:`` group of a graph file (or the whole graph with
``--compose``) as ``python -m basesense.compose '<json>'``, the JSON a list of
``{"package", "executable", "name", "ros_args"}``: the same node classes the executables run, each
with its own command line (``--ros-args -r __node:=... --params-file ...``), so a composed node reads
the same parameters as its own process would. What changes is the transport: a message between two
nodes of the group goes through the process's own DDS participant (Fast DDS delivers it in memory,
without the loopback network) and is handled by the same executor, so a lockstep period pays
in-process hand-offs instead of loopback DDS hops. One process per node stays the default.

The executor (:class:`LoopExecutor`) serves the nodes' subscriptions from a wait set that holds only
them, rebuilt cheaply each time; rclpy's own executor, which rebuilds a wait set of every entity of
every node (parameter services, timers, events: its bookkeeping cost more than the lockstep
callbacks themselves), is polled without blocking every few milliseconds for everything else.

A node's class is found from its executable's console-script entry point (``<package>.node:main``):
the one ``rclpy.node.Node`` subclass its module defines. A node that drives its own loop cannot
share an executor: such a class says why in ``compose_refusal()`` (arm_sim in ``free`` mode), and the
group stops at start-up with that reason. A node with a ``finished`` attribute (identification) ends
the process when it becomes true, with the node's ``exit_code``.
"""
from __future__ import annotations

import importlib
import importlib.metadata
import inspect
import json
import sys

EXIT_SETUP = 2  # as a node's own main: a start-up problem the user can fix


class ComposeError(Exception):
    """A group that cannot be composed: the message says which node and why."""


def entry_point(package: str, executable: str) -> str:
    """``module:function`` of ``<package>``'s executable ``executable`` (its console script)."""
    wanted = package.replace("-", "_")
    for ep in importlib.metadata.entry_points(group="console_scripts"):
        if ep.name == executable and ep.dist is not None and (
                ep.dist.name.replace("-", "_") == wanted or ep.value.startswith(wanted + ".")):
            return ep.value
    raise ComposeError(f"no executable {executable!r} in package {package!r} (console_scripts)")


def node_class(package: str, executable: str):
    """The Node subclass behind ``<package>``'s executable ``executable``."""
    from rclpy.node import Node

    module = importlib.import_module(entry_point(package, executable).split(":")[0])
    classes = [c for _, c in inspect.getmembers(module, inspect.isclass)
               if issubclass(c, Node) and c.__module__ == module.__name__]
    if len(classes) != 1:
        raise ComposeError(f"{package}/{executable}: module {module.__name__} defines "
                           f"{len(classes)} node classes, expected exactly one")
    return classes[0]


def with_arguments(cls, ros_args: list[str]):
    """``cls`` whose rclpy Node is built with this node's own command line (not the process's):
    a class between ``cls`` and ``Node`` in the MRO adds ``cli_args`` to ``Node.__init__``."""
    from rclpy.node import Node

    class OwnArguments(Node):
        def __init__(self, node_name, *args, **kwargs):
            kwargs.setdefault("cli_args", list(ros_args))
            kwargs.setdefault("use_global_arguments", False)
            super().__init__(node_name, *args, **kwargs)

    return type(cls.__name__, (cls, OwnArguments), {"__module__": cls.__module__})


class LoopExecutor:
    """The composed nodes' executor: subscriptions first (see the module doc), the rest polled.

    ``poll`` (s): how often rclpy's executor gets a non-blocking turn while messages flow (services,
    timers, parameter events); ``idle`` (s): the longest wait for a message before it gets one anyway.
    """

    def __init__(self, nodes, context, poll: float = 0.005, idle: float = 0.01):
        from rclpy.executors import SingleThreadedExecutor

        self.nodes = list(nodes)
        self.context = context
        self.others = SingleThreadedExecutor(context=context)
        for node in self.nodes:
            self.others.add_node(node)
        self.poll, self.idle_ns = poll, int(idle * 1e9)
        self._subs: list = []
        self._by_pointer: dict = {}
        self._wait_set = None

    def _subscriptions(self):
        subs = [s for node in self.nodes for s in node.subscriptions]
        if subs != self._subs:
            from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy

            self._subs = subs
            self._by_pointer = {s.handle.pointer: s for s in subs}
            self._wait_set = _rclpy.WaitSet(len(subs), 0, 0, 0, 0, 0, self.context.handle)
        return subs

    def spin_once(self) -> None:
        """One turn of the group's executor."""
        import time

        from rclpy.subscription import Subscription

        subs = self._subscriptions()
        wait_set = self._wait_set
        wait_set.clear_entities()
        for sub in subs:
            wait_set.add_subscription(sub.handle)
        wait_set.wait(self.idle_ns)
        ready = wait_set.get_ready_entities("subscription")
        for pointer in ready:
            sub = self._by_pointer[pointer]
            with sub.handle:
                taken = sub.handle.take_message(sub.msg_type, sub.raw)
            if taken is None:
                continue
            if sub._callback_type is Subscription.CallbackType.MessageOnly:
                sub.callback(taken[0])
            else:
                sub.callback(*taken)
        now = time.monotonic()
        if not ready or now - getattr(self, "_polled", 0.0) >= self.poll:
            self._polled = now
            self.others.spin_once(timeout_sec=0.0)

    def shutdown(self) -> None:
        """Shut the group's executor down."""
        self.others.shutdown(timeout_sec=1.0)


def main(argv: list[str] | None = None) -> int:
    """Run the nodes of one ``process:`` group of a graph in this process, on one executor; the exit status."""
    import rclpy
    from rclpy.exceptions import ParameterException
    from rclpy.executors import ExternalShutdownException

    from basesense_ros.params import UnknownParameterError, refuse_undeclared

    argv = sys.argv if argv is None else argv
    if len(argv) != 2:
        print("usage: python -m basesense.compose '<json list of nodes>'", file=sys.stderr)
        return EXIT_SETUP
    specs = json.loads(argv[1])
    rclpy.init(args=[argv[0]])
    nodes = []
    code = 0
    try:
        for spec in specs:
            cls = node_class(spec["package"], spec["executable"])
            node = with_arguments(cls, spec["ros_args"])()
            nodes.append(node)
            refuse_undeclared(node)
            refusal = getattr(node, "compose_refusal", lambda: None)()
            if refusal:
                raise ComposeError(f"{spec['name']}: {refusal}")
        executor = LoopExecutor(nodes, nodes[0].context)
        ending = [n for n in nodes if hasattr(n, "finished")]
        while rclpy.ok() and not any(n.finished for n in ending):
            executor.spin_once()
        done = [n for n in ending if n.finished]
        code = getattr(done[0], "exit_code", 0) if done else 0
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        if all(n.context.ok() for n in nodes) and rclpy.ok():
            raise
    except UnknownParameterError:
        code = EXIT_SETUP  # the node has logged the ERROR line
    except (ComposeError, ValueError, FileNotFoundError, ParameterException) as err:
        print(f"basesense compose: {err}", file=sys.stderr)
        code = EXIT_SETUP
    finally:
        for node in nodes:
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return code


if __name__ == "__main__":
    sys.exit(main())
