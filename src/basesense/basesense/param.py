"""``basesense param list|get|set|describe|dump|load``: a node's parameters (like ``ros2 param``).

Everything goes through the node's standard rcl_interfaces services
(``/<node>/list_parameters``, ``get_parameters``, ``set_parameters``, ``describe_parameters``),
the calls ``ros2 param`` makes. Values on the command line are YAML scalars, as for ``ros2 param``:
``12`` integer, ``12.0`` double, ``true`` bool, ``abc`` string, ``[1.0, 2.0]`` double array. An
integer given for a double parameter is taken as that double; any other type mismatch is refused
with the type the node declared.

``dump`` writes a ``<node>: ros__parameters: {...}`` file that ``--params-file`` accepts (doubles
keep their decimal point); ``load`` applies such a file to a running node.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path
from typing import Any

import yaml

from .graph import format_param_value
from .ros_env import CommandError, RosSession, add_ros_arguments, full_node_name
from basesense_ros.param_spec import flatten

# rcl_interfaces/msg/ParameterType values
NOT_SET, BOOL, INTEGER, DOUBLE, STRING = 0, 1, 2, 3, 4
BYTE_ARRAY, BOOL_ARRAY, INTEGER_ARRAY, DOUBLE_ARRAY, STRING_ARRAY = 5, 6, 7, 8, 9
TYPE_NAMES = {NOT_SET: "not set", BOOL: "boolean", INTEGER: "integer", DOUBLE: "double",
              STRING: "string", BYTE_ARRAY: "byte array", BOOL_ARRAY: "boolean array",
              INTEGER_ARRAY: "integer array", DOUBLE_ARRAY: "double array",
              STRING_ARRAY: "string array"}
EXAMPLES = {BOOL: "true", INTEGER: "3", DOUBLE: "1.0", STRING: "text",
            BOOL_ARRAY: "[true, false]", INTEGER_ARRAY: "[1, 2]", DOUBLE_ARRAY: "[1.0, 2.0]",
            STRING_ARRAY: "[a, b]"}
_FIELDS = {BOOL: "bool_value", INTEGER: "integer_value", DOUBLE: "double_value",
           STRING: "string_value", BYTE_ARRAY: "byte_array_value",
           BOOL_ARRAY: "bool_array_value", INTEGER_ARRAY: "integer_array_value",
           DOUBLE_ARRAY: "double_array_value", STRING_ARRAY: "string_array_value"}


# -- values -------------------------------------------------------------------------------------
def python_to_value(value: Any):
    """A Python value (from YAML) as an rcl_interfaces ParameterValue."""
    from rcl_interfaces.msg import ParameterValue

    if isinstance(value, bool):
        return ParameterValue(type=BOOL, bool_value=value)
    if isinstance(value, int):
        return ParameterValue(type=INTEGER, integer_value=value)
    if isinstance(value, float):
        return ParameterValue(type=DOUBLE, double_value=value)
    if isinstance(value, str):
        return ParameterValue(type=STRING, string_value=value)
    if isinstance(value, (list, tuple)):
        items = list(value)
        if items and all(isinstance(v, bool) for v in items):
            return ParameterValue(type=BOOL_ARRAY, bool_array_value=items)
        if items and all(isinstance(v, int) and not isinstance(v, bool) for v in items):
            return ParameterValue(type=INTEGER_ARRAY, integer_array_value=items)
        if items and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in items):
            return ParameterValue(type=DOUBLE_ARRAY, double_array_value=[float(v) for v in items])
        if all(isinstance(v, str) for v in items):  # [] included
            return ParameterValue(type=STRING_ARRAY, string_array_value=items)
    raise CommandError(f"{value!r} is not a ROS parameter value (a bool, integer, double, string "
                       "or a list of one of those)")


def parse_value(text: str):
    """Command-line text as a ParameterValue, read as YAML like ``ros2 param set`` does."""
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        value = text
    if value is None:
        value = text
    return python_to_value(value)


def value_to_python(value) -> Any:
    """The Python value of an rcl_interfaces ParameterValue (None if not set)."""
    if value.type == NOT_SET:
        return None
    data = getattr(value, _FIELDS[value.type])
    if value.type == BYTE_ARRAY:
        return [b[0] if isinstance(b, bytes) else int(b) for b in data]
    if value.type >= BYTE_ARRAY:
        return list(data)
    return data


def describe_value(value) -> str:
    """The value as YAML text (what you would type to set it)."""
    py = value_to_python(value)
    if value.type == STRING:
        return py
    return format_param_value(py) if py is not None else "(not set)"


def conform_value(value, descriptor, name: str, node: str, text: str):
    """``value`` converted to the type the node declared for ``name``, or a CommandError."""
    from rcl_interfaces.msg import ParameterValue

    if descriptor.read_only:
        raise CommandError(f"parameter {name!r} of {node} is read-only")
    want = descriptor.type
    if want in (NOT_SET, value.type) or getattr(descriptor, "dynamic_typing", False):
        return value
    if want == DOUBLE and value.type == INTEGER:
        return ParameterValue(type=DOUBLE, double_value=float(value.integer_value))
    if want == DOUBLE_ARRAY and value.type == INTEGER_ARRAY:
        return ParameterValue(type=DOUBLE_ARRAY,
                              double_array_value=[float(v) for v in value.integer_array_value])
    if want == STRING_ARRAY and value.type == STRING_ARRAY:
        return value
    raise CommandError(
        f"parameter {name!r} of {node} is {_a(want)}, but {text!r} is {_a(value.type)}; "
        f"give {_a(want)} such as {EXAMPLES.get(want, '...')}")


def _a(kind: int) -> str:
    word = TYPE_NAMES.get(kind, str(kind))
    return ("an " if word[0] in "aeiou" else "a ") + word


def _node_keys_match(key: str, node: str) -> bool:
    """Does a params-file key (``/talker``, ``talker``, ``/**``, ``/arm/*``) name ``node``?"""
    key = full_node_name(str(key))
    pattern = "".join(".*" if part == "**" else "[^/]*" if part == "*" else re.escape(part)
                      for part in re.split(r"(\*\*|\*)", key))
    return re.fullmatch(pattern, node) is not None


def read_params_file(path: Path | str, node: str) -> dict[str, Any]:
    """The parameters a params file gives ``node`` (wildcard entries first, exact ones win)."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise CommandError(f"parameter file {str(path)!r} not found") from None
    except yaml.YAMLError as exc:
        raise CommandError(f"parameter file {str(path)!r} is not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise CommandError(f"{path} is not a parameter file (<node>: ros__parameters: ...)")
    keys = [k for k in data if _node_keys_match(k, node)]
    if not keys:
        raise CommandError(f"{path} has no parameters for {node}; it has: "
                           f"{', '.join(map(str, data)) or '(nothing)'}")
    keys.sort(key=lambda k: "*" not in str(k))  # wildcards first
    params: dict[str, Any] = {}
    for key in keys:
        entry = data[key]
        if not isinstance(entry, dict) or "ros__parameters" not in entry:
            raise CommandError(f"{path}: entry {key!r} has no ros__parameters")
        params.update(flatten(entry["ros__parameters"] or {}))
    return params


def params_file_text(node: str, params: dict[str, Any]) -> str:
    """YAML for ``--params-file``: ``<node>: ros__parameters: {...}``, dotted names nested."""
    tree: dict[str, Any] = {}
    for name in sorted(params):
        *parents, leaf = name.split(".")
        branch = tree
        for part in parents:
            branch = branch.setdefault(part, {})
        branch[leaf] = params[name]
    return yaml.safe_dump({node: {"ros__parameters": tree}}, default_flow_style=False,
                          sort_keys=True)


# -- the remote node ----------------------------------------------------------------------------
class NodeParameters:
    """The parameters of one running node, through its parameter services."""

    def __init__(self, session: RosSession, node: str, timeout: float):
        from rclpy.parameter_client import AsyncParameterClient

        self.session = session
        self.timeout = timeout
        self.node = session.require_node(node, timeout)
        self.client = AsyncParameterClient(session.node, self.node)
        if not session.spin_until(self.client.services_are_ready, timeout):
            raise CommandError(f"node {self.node} offers no parameter services (within "
                               f"{timeout:g} s)")

    def _call(self, future, service: str):
        return self.session.call(future, self.timeout, f"{self.node}/{service}")

    def names(self, prefixes: list[str] | None = None) -> list[str]:
        """The node's parameter names (under ``prefixes`` if given), sorted."""
        result = self._call(self.client.list_parameters(prefixes or [], 0), "list_parameters")
        return sorted(result.result.names)

    def values(self, names: list[str]) -> list:
        """The ParameterValue of each of ``names``."""
        return list(self._call(self.client.get_parameters(names), "get_parameters").values)

    def descriptors(self, names: list[str]) -> list:
        """The ParameterDescriptor of each of ``names``."""
        return list(self._call(self.client.describe_parameters(names),
                               "describe_parameters").descriptors)

    def descriptor(self, name: str):
        """The descriptor of ``name`` (CommandError naming the nearest declared name if there is none)."""
        found = [d for d in self.descriptors([name]) if d.name == name]
        if not found:
            from basesense_ros.params import nearest

            names = self.names()
            near = nearest(name, names)
            raise CommandError(f"parameter {name!r} is not declared on {self.node}"
                               + (f" (did you mean {near!r}?)" if near else "")
                               + f"; parameters: {', '.join(names) or '(none)'}")
        return found[0]

    def set(self, values: dict[str, Any]) -> list[tuple[str, bool, str]]:
        """Set ``{name: ParameterValue}``; returns ``[(name, successful, reason)]``."""
        from rcl_interfaces.msg import Parameter

        params = [Parameter(name=n, value=v) for n, v in values.items()]
        results = self._call(self.client.set_parameters(params), "set_parameters").results
        return [(p.name, r.successful, r.reason) for p, r in zip(params, results)]

    def dump(self) -> dict[str, Any]:
        """Every parameter's value, as ``ros2 param dump`` writes them."""
        names = self.names()
        out = {}
        for name, value in zip(names, self.values(names)):
            if value.type in (NOT_SET, BYTE_ARRAY):
                print(f"# skipped {name}: {TYPE_NAMES[value.type]} values cannot go in a "
                      "params file", file=sys.stderr)
                continue
            out[name] = value_to_python(value)
        return out


# -- commands -----------------------------------------------------------------------------------
def _describe_text(d) -> str:
    lines = [f"Parameter name: {d.name}", f"  Type: {TYPE_NAMES.get(d.type, d.type)}"]
    if d.description:
        lines.append(f"  Description: {d.description}")
    constraints = []
    if d.read_only:
        constraints.append("    Read only: true")
    if getattr(d, "dynamic_typing", False):
        constraints.append("    Dynamic typing: true")
    for r in list(d.floating_point_range) + list(d.integer_range):
        constraints += [f"    Min value: {r.from_value}", f"    Max value: {r.to_value}"]
        if r.step:
            constraints.append(f"    Step: {r.step}")
    if d.additional_constraints:
        constraints.append(f"    Additional constraints: {d.additional_constraints}")
    if constraints:
        lines += ["  Constraints:", *constraints]
    return "\n".join(lines)


_TYPE_WORDS = {BOOL: "Boolean value is", INTEGER: "Integer value is", DOUBLE: "Double value is",
               STRING: "String value is", BYTE_ARRAY: "Byte values are",
               BOOL_ARRAY: "Boolean values are", INTEGER_ARRAY: "Integer values are",
               DOUBLE_ARRAY: "Double values are", STRING_ARRAY: "String values are"}


def _run(args: argparse.Namespace) -> int:
    with RosSession("param", args.domain_id) as session:
        if args.verb == "list" and not args.node:
            session.settle(min(args.timeout, 3.0))
            for node in session.node_names():
                print(f"{node}:")
                try:
                    names = NodeParameters(session, node, args.timeout).names()
                except CommandError as exc:
                    print(f"  ({exc})")
                    continue
                for name in names:
                    print(f"  {name}")
            return 0
        params = NodeParameters(session, args.node, args.timeout)
        return VERBS[args.verb](params, args)


def _list(params: NodeParameters, args) -> int:
    names = params.names(args.prefixes)
    types = {}
    if args.param_type and names:
        types = {d.name: d.type for d in params.descriptors(names)}
    for name in names:
        print(f"  {name}" + (f" (type: {TYPE_NAMES.get(types.get(name), '?')})"
                              if args.param_type else ""))
    return 0


def _get(params: NodeParameters, args) -> int:
    (value,) = params.values([args.name]) or [None]
    if value is None or value.type == NOT_SET:
        raise CommandError(f"parameter {args.name!r} is not set on {params.node}; parameters: "
                           f"{', '.join(params.names()) or '(none)'}")
    text = describe_value(value)
    print(text if args.hide_type else f"{_TYPE_WORDS[value.type]}: {text}")
    return 0


def _set(params: NodeParameters, args) -> int:
    descriptor = params.descriptor(args.name)
    value = conform_value(parse_value(args.value), descriptor, args.name, params.node, args.value)
    ((_, ok, reason),) = params.set({args.name: value})
    if not ok:
        raise CommandError(f"{params.node} refused {args.name} = {describe_value(value)}: "
                           f"{reason or '(no reason given)'}")
    print("Set parameter successful")
    return 0


def _describe(params: NodeParameters, args) -> int:
    for name in args.names:
        print(_describe_text(params.descriptor(name)))
    return 0


def _dump(params: NodeParameters, args) -> int:
    text = params_file_text(params.node, params.dump())
    if args.output:
        from basesense_io.outputs import write_text  # temp file + rename: never half a file
        write_text(args.output, text)
        print(f"wrote the parameters of {params.node} to {args.output}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return 0


def _load(params: NodeParameters, args) -> int:
    """Set every parameter of the file the node declares and may change; list what was skipped and
    why (to stderr): read-only ones (fixed at start-up: unchanged ones are harmless, as in a dump
    loaded back; a different value needs a restart with --params-file), names the node does not
    declare (with the nearest declared name), values of the wrong type, values the node refused.
    Exit status 1 when anything of the file was not applied, 0 when only unchanged read-only
    values were skipped."""
    from basesense_ros.params import nearest

    wanted = read_params_file(args.file, params.node)
    names = list(wanted)
    descriptors = {d.name: d for d in params.descriptors(names)} if names else {}
    if len(descriptors) < len(names):  # some are undeclared: describe one by one
        descriptors = {}
        for name in names:
            found = [d for d in params.descriptors([name]) if d.name == name]
            if found:
                descriptors[name] = found[0]
    declared = None
    known = [n for n in names if n in descriptors]  # get_parameters fails as a whole on an undeclared name
    current = dict(zip(known, params.values(known))) if known else {}
    to_set, failures, unchanged = {}, [], []
    for name, py in wanted.items():
        desc = descriptors.get(name)
        if desc is None:
            declared = params.names() if declared is None else declared
            near = nearest(name, declared)
            failures.append(f"{name}: not declared on {params.node}"
                            + (f" (did you mean '{near}'?)" if near else ""))
            continue
        value = python_to_value(py)
        if desc.read_only:
            now = describe_value(current[name]) if name in current else "(unknown)"
            if name in current and value_to_python(current[name]) == py:
                unchanged.append(f"{name}: read-only, value unchanged ({now})")
            else:
                failures.append(f"{name}: read-only (fixed at start-up, the node keeps {now}; restart it "
                                f"with --params-file to change it)")
            continue
        try:
            to_set[name] = conform_value(value, desc, name, params.node, format_param_value(py))
        except CommandError as exc:
            failures.append(f"{name}: {exc}")
    for name, ok, reason in (params.set(to_set) if to_set else []):
        if ok:
            print(f"Set parameter {name} successful")
        else:
            failures.append(f"{name}: {reason or 'refused'}")
    skipped = failures + unchanged
    if skipped:
        text = (f"skipped {len(skipped)} of the {len(names)} parameter(s) of {args.file} on "
                f"{params.node}:\n  " + "\n  ".join(skipped))
        if failures:
            raise CommandError(f"{len(failures)} parameter(s) not set; {text}")
        print(text, file=sys.stderr)
    return 0


VERBS = {"list": _list, "get": _get, "set": _set, "describe": _describe, "dump": _dump,
         "load": _load}


def add_parser(subparsers) -> None:
    """The ``param`` command (list, get, set, describe, dump, load) on ``subparsers``."""
    parser = subparsers.add_parser(
        "param", help="list, get, set, describe, dump, load a node's parameters (like ros2 param)",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    verbs = parser.add_subparsers(dest="verb", metavar="<verb>", required=True)

    def verb(name: str, help_text: str, node_optional: bool = False) -> argparse.ArgumentParser:
        p = verbs.add_parser(name, help=help_text)
        p.add_argument("node", nargs="?" if node_optional else None,
                       help="node name, e.g. /talker" + (" (default: every node)"
                                                          if node_optional else ""))
        add_ros_arguments(p, timeout=5.0,
                          timeout_help="seconds to wait for the node and each service reply")
        p.set_defaults(func=_run)
        return p

    p = verb("list", "names of the node's parameters", node_optional=True)
    p.add_argument("--prefixes", nargs="*", default=[], help="only names under these prefixes")
    p.add_argument("--param-type", action="store_true", help="show each parameter's type")
    p = verb("get", "value of one parameter")
    p.add_argument("name", help="parameter name, e.g. sensor.noise_sigma")
    p.add_argument("--hide-type", action="store_true", help="print only the value")
    p = verb("set", "set one parameter (YAML value: 12 integer, 12.0 double, true, [1.0, 2.0])")
    p.add_argument("name", help="parameter name, e.g. sensor.noise_sigma")
    p.add_argument("value", help="the value as YAML")
    p = verb("describe", "type, description and constraints of parameters")
    p.add_argument("names", nargs="+", metavar="name", help="parameter names")
    p = verb("dump", "all parameters as a --params-file YAML")
    p.add_argument("--output", "-o", help="file to write (default stdout)")
    p = verb("load", "apply a params file (<node>: ros__parameters: ...) to the running node")
    p.add_argument("file", help="params file, e.g. from basesense param dump")
