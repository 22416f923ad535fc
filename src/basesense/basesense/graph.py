"""A graph of ROS nodes to start together: the file ``basesense launch`` reads.

Graph file (YAML)::

    env:                          # optional, for every node
      RCUTILS_COLORIZED_OUTPUT: "0"
    nodes:
      - package: arm_sim          # required: an ament package ...
        executable: sim           # ... and an executable in <prefix>/lib/<package>/
        name: sim                 # node name (default: the executable); -r __node:=<name>
        namespace: /arm           # optional; -r __ns:=<namespace>
        params_files: [sim.yaml]  # optional; --params-file, relative to this file's folder
        parameters:               # optional; -p name:=value (after the files, so they win)
          rate_hz: 1000.0         # a double must be written with a decimal point
          joints: [j1, j2]
        remappings:               # optional; -r from:=to
          joint_states: /arm/joint_states
        env: {SIM_SEED: "3"}      # optional; on top of the top-level env
        args: [--verbose]         # optional; before --ros-args
        process: loop             # optional; nodes naming the same process share one
                                  # (basesense.compose: one executor, in-process hand-offs)

Each node becomes the command line::

    <prefix>/lib/<package>/<executable> [args...] --ros-args -r __node:=<name> [-r __ns:=<ns>]
        [--params-file <file>]... [-p <name>:=<value>]... [-r <from>:=<to>]...

Nodes without ``process:`` run one process each (the default, as ``ros2 run`` would); ``basesense
launch --compose`` puts every node without one into a single process.

Load with :meth:`Graph.load` (file) or :meth:`Graph.from_dict`; run with
:class:`basesense.launch.LaunchedGraph`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .ros_env import CommandError, full_node_name
from basesense_ros.param_spec import flatten

NODE_KEYS = {"package", "executable", "name", "namespace", "params_files", "parameters",
             "remappings", "env", "args", "process"}
GRAPH_KEYS = {"nodes", "env"}


def graph_format() -> str:
    """The graph file format: this module's documentation up to its Python API."""
    return __doc__.split("Load with")[0].strip() + "\n"


def format_param_value(value: Any) -> str:
    """A value as ``-p name:=<value>`` needs it (YAML; doubles keep their decimal point)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        text = repr(value)
        if "." not in text and "e" not in text and "n" not in text:
            text += ".0"
        elif "e" in text and "." not in text:
            mantissa, exponent = text.split("e")
            text = f"{mantissa}.0e{exponent}"
        return text
    if isinstance(value, str):
        # Quote strings YAML would read as something else (numbers, booleans, lists...).
        try:
            plain = bool(value) and yaml.safe_load(value) == value
        except yaml.YAMLError:
            plain = False
        if plain and not any(c in value for c in ":#,[]{}'\""):
            return value
        return "'" + value.replace("'", "''") + "'"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(format_param_value(v) for v in value) + "]"
    raise CommandError(f"cannot pass {value!r} ({type(value).__name__}) as a ROS parameter")


def missing_params_file(path: Path, where: str) -> None:
    """CommandError naming ``where`` when the params file ``path`` is not a readable file (rclpy
    would stop the node with a traceback)."""
    if not path.is_file():
        raise CommandError(f"{where}: params file {str(path)!r} "
                           f"{'is not a file' if path.exists() else 'does not exist'}")


def _str_map(value: Any, where: str) -> dict[str, str]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise CommandError(f"{where} must be a mapping, got {type(value).__name__}")
    return {str(k): str(v) for k, v in value.items()}


@dataclass
class NodeSpec:
    """One node of a :class:`Graph`."""

    package: str
    executable: str
    name: str = ""
    namespace: str = ""
    params_files: list[Path] = field(default_factory=list)
    parameters: dict[str, Any] = field(default_factory=dict)
    remappings: dict[str, str] = field(default_factory=dict)
    env: dict[str, str] = field(default_factory=dict)
    args: list[str] = field(default_factory=list)
    process: str = ""  # a group name: nodes naming the same one run in one process

    def __post_init__(self) -> None:
        if not self.name:
            self.name = self.executable
        self.params_files = [Path(p) for p in self.params_files]
        self.parameters = flatten(self.parameters)

    @property
    def full_name(self) -> str:
        """The node's fully qualified name, namespace included."""
        return full_node_name(self.name, self.namespace)

    def ros_args(self) -> list[str]:
        """Everything after the executable: ``args... --ros-args -r __node:=... ...``."""
        out = [str(a) for a in self.args]
        out += ["--ros-args", "-r", f"__node:={self.name}"]
        if self.namespace:
            out += ["-r", f"__ns:={full_node_name('', self.namespace).rstrip('/') or '/'}"]
        for path in self.params_files:
            out += ["--params-file", str(path)]
        for key, value in self.parameters.items():
            out += ["-p", f"{key}:={format_param_value(value)}"]
        for src, dst in self.remappings.items():
            out += ["-r", f"{src}:={dst}"]
        return out

    def command(self) -> list[str]:
        """The full command line (the executable found through the ament index)."""
        from .run import find_executable

        return [str(find_executable(self.package, self.executable)), *self.ros_args()]

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], base_dir: Path, index: int = 0) -> NodeSpec:
        """The node at ``nodes[index]`` of a graph file's mapping ``data`` (paths relative to ``base_dir``);
        CommandError naming the field."""
        where = f"nodes[{index}]"
        if not isinstance(data, Mapping):
            raise CommandError(f"{where} must be a mapping with package, executable, name")
        unknown = set(data) - NODE_KEYS
        if unknown:
            raise CommandError(f"{where}: unknown key(s) {', '.join(sorted(unknown))}; "
                               f"allowed: {', '.join(sorted(NODE_KEYS))}")
        for key in ("package", "executable"):
            if not data.get(key):
                raise CommandError(f"{where}: '{key}' is required")
        files = data.get("params_files") or []
        if isinstance(files, (str, Path)):
            files = [files]
        paths = []
        for i, f in enumerate(files):
            p = Path(str(f)).expanduser()
            p = p if p.is_absolute() else (base_dir / p).resolve()
            missing_params_file(p, f"{where}.params_files[{i}]")
            paths.append(p)
        parameters = data.get("parameters") or {}
        if not isinstance(parameters, Mapping):
            raise CommandError(f"{where}.parameters must be a mapping name: value")
        args = data.get("args") or []
        if isinstance(args, str):
            args = [args]
        return cls(package=str(data["package"]), executable=str(data["executable"]),
                   name=str(data.get("name") or ""), namespace=str(data.get("namespace") or ""),
                   params_files=paths, parameters=dict(parameters),
                   remappings=_str_map(data.get("remappings"), f"{where}.remappings"),
                   env=_str_map(data.get("env"), f"{where}.env"), args=[str(a) for a in args],
                   process=str(data.get("process") or ""))


@dataclass
class Graph:
    """Nodes to start together, plus environment variables for all of them."""

    nodes: list[NodeSpec]
    env: dict[str, str] = field(default_factory=dict)
    source: Path | None = None

    def __post_init__(self) -> None:
        seen: set[str] = set()
        for node in self.nodes:
            if node.full_name in seen:
                raise CommandError(f"two nodes are named {node.full_name!r}; names must differ")
            seen.add(node.full_name)
        if not self.nodes:
            raise CommandError("the graph has no nodes")

    def processes(self, compose: bool = False) -> dict[str, list[NodeSpec]]:
        """The processes to start: name -> its nodes. A node without ``process:`` gets one of its
        own named after it, or with ``compose`` joins the others in one named ``graph``."""
        groups: dict[str, list[NodeSpec]] = {}
        for node in self.nodes:
            groups.setdefault(node.process or ("graph" if compose else node.name), []).append(node)
        names = {n.name for n in self.nodes}
        for group, members in groups.items():
            if group in names and [m.name for m in members] != [group]:
                raise CommandError(f"process {group!r} has the name of another node; name it differently")
            if len(members) > 1 and any(m.args or m.env for m in members):
                raise CommandError(f"process {group!r}: a node sharing a process takes no 'args' or "
                                   f"'env' of its own ({', '.join(m.name for m in members if m.args or m.env)})")
        return groups

    def node(self, name: str) -> NodeSpec:
        """The node named ``name`` (plain or fully qualified); KeyError if the graph has none."""
        for node in self.nodes:
            if name in (node.name, node.full_name):
                return node
        raise KeyError(name)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], base_dir: Path | str = ".",
                  source: Path | None = None) -> Graph:
        """The graph of the mapping ``data`` (paths relative to ``base_dir``; ``source`` the file it came
        from); CommandError naming the field."""
        if not isinstance(data, Mapping):
            raise CommandError("a graph must be a mapping with a 'nodes:' list")
        unknown = set(data) - GRAPH_KEYS
        if unknown:
            raise CommandError(f"unknown top-level key(s) {', '.join(sorted(unknown))}; "
                               f"allowed: {', '.join(sorted(GRAPH_KEYS))}")
        nodes = data.get("nodes")
        if not isinstance(nodes, list):
            raise CommandError("a graph needs a 'nodes:' list")
        base = Path(base_dir)
        return cls(nodes=[NodeSpec.from_dict(n, base, i) for i, n in enumerate(nodes)],
                   env=_str_map(data.get("env"), "env"), source=source)

    @classmethod
    def load(cls, path: Path | str) -> Graph:
        """The graph of the YAML file ``path`` (CommandError naming the file and field if it is not one)."""
        path = Path(path)
        try:
            data = yaml.safe_load(path.read_text())
        except FileNotFoundError:
            raise CommandError(f"graph file {str(path)!r} not found") from None
        except yaml.YAMLError as exc:
            raise CommandError(f"graph file {str(path)!r} is not valid YAML: {exc}") from None
        try:
            return cls.from_dict(data or {}, base_dir=path.resolve().parent, source=path)
        except CommandError as exc:
            raise CommandError(f"{path}: {exc}") from None
