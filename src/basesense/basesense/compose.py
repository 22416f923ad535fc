"""Several basesense nodes in one process, on one executor (a graph's ``process:`` group).

``basesense launch`` runs each ``process:`` group of a graph file (or the whole graph with
``--compose``) as ``python -m basesense.compose '<json>'``, the JSON a list of
``{"package", "executable", "name", "ros_args"}``: the same node classes the executables run, each
with its own command line (``--ros-args -r __node:=... --params-file ...``), so a composed node reads
the same parameters as its own process would. What changes is the transport: a message between two
nodes of the group goes through the process's own DDS participant (Fast DDS delivers it in memory,
without the loopback network) and is handled by the same executor, so a lockstep period pays
in-process hand-offs instead of loopback DDS hops. One process per node stays the default.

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


def main(argv: list[str] | None = None) -> int:
    import rclpy
    from rclpy.exceptions import ParameterException
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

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
            refusal = getattr(node, "compose_refusal", lambda: None)()
            if refusal:
                raise ComposeError(f"{spec['name']}: {refusal}")
        executor = SingleThreadedExecutor()
        for node in nodes:
            executor.add_node(node)
        ending = [n for n in nodes if hasattr(n, "finished")]
        while rclpy.ok() and not any(n.finished for n in ending):
            executor.spin_once(timeout_sec=0.1)
        done = [n for n in ending if n.finished]
        code = getattr(done[0], "exit_code", 0) if done else 0
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        if all(n.context.ok() for n in nodes) and rclpy.ok():
            raise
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
