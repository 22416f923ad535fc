"""ROS parameters declared with descriptors, ranges and descriptions, validated with a reason.

A node lists its parameters as :class:`Param` specs; :class:`ParamSet` declares them (so
``ros2 param describe`` shows type, range and description), rejects invalid values with a specific
reason (which parameter, which value, what was expected) and calls the node back with the accepted
changes. Doubles must be given as doubles (``12.0``, not ``12``) as everywhere in ROS 2.

rclpy ignores an override (``-p name:=value``, a ``--params-file`` entry) of a parameter the node
never declares, so a misspelt name would leave the node running on its default without a word:
:func:`refuse_undeclared` (called by every node's ``main`` once the node is built, per-joint
parameters included) refuses them at start-up, naming the nearest declared name.
"""
from __future__ import annotations

import difflib
from typing import Any, Callable

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.exceptions import ParameterException
from rclpy.node import Node
from rclpy.parameter import Parameter

from basesense_ros.param_spec import Param


def descriptor(spec: Param) -> ParameterDescriptor:
    """The ROS descriptor of ``spec``: description with unit and choices, integer or floating-point range."""
    text = spec.description + (f" [{spec.unit}]" if spec.unit else "")
    if spec.choices:
        text += f" (one of: {', '.join(spec.choices)})"
    if spec.length is not None:
        text += f" ({spec.length} values)"
    d = ParameterDescriptor(name=spec.name, description=text, read_only=spec.read_only)
    if spec.low is not None and spec.high is not None and not isinstance(spec.default, (list, bool)):
        if isinstance(spec.default, int):
            d.integer_range = [IntegerRange(from_value=int(spec.low), to_value=int(spec.high), step=0)]
        else:
            d.floating_point_range = [FloatingPointRange(from_value=float(spec.low),
                                                         to_value=float(spec.high), step=0.0)]
    elif spec.low is not None or spec.high is not None:
        d.additional_constraints = f"each value in [{spec.low}, {spec.high}]"
    return d


def _plain(value: Any) -> Any:
    """Parameter values as plain Python (arrays as lists)."""
    return list(value) if isinstance(value, (list, tuple)) or hasattr(value, "tolist") else value


class ParamSet:
    """Declares ``specs`` on ``node`` and validates every later change.

    ``on_change(changes: dict)`` is called with the accepted new values (after validation); it may
    raise ValueError to refuse a combination, and its message becomes the reason.
    """

    def __init__(self, node: Node, specs: list[Param],
                 on_change: Callable[[dict[str, Any]], None] | None = None):
        self.node = node
        self.specs = {p.name: p for p in specs}
        self.on_change = on_change
        self.values: dict[str, Any] = {}
        for spec in specs:
            self._declare(spec)
        node.add_on_set_parameters_callback(self._on_set)

    def _declare(self, spec: Param) -> None:
        if isinstance(spec.default, list) and not spec.default:
            raise ValueError(f"parameter {spec.name}: give a typed non-empty default")
        try:
            got = _plain(self.node.declare_parameter(spec.name, spec.default, descriptor(spec)).value)
        except ParameterException as err:  # e.g. a --params-file value of the wrong type or range
            raise ValueError(f"invalid start-up parameter {spec.name}: {err}") from None
        reason = spec.validate(got)
        if reason:
            raise ValueError(f"invalid start-up parameter: {reason}")
        self.values[spec.name] = got

    def add(self, specs: list[Param]) -> None:
        """Declare more parameters (e.g. per-joint ones once the joints are known)."""
        for spec in specs:
            self.specs[spec.name] = spec
            self._declare(spec)

    def __getitem__(self, name: str) -> Any:
        return self.values[name]

    def _on_set(self, params: list[Parameter]) -> SetParametersResult:
        changes = {}
        for p in params:
            spec = self.specs.get(p.name)
            if spec is None:
                continue
            value = _plain(p.value)
            reason = spec.validate(value)
            if reason:
                return SetParametersResult(successful=False, reason=reason)
            changes[p.name] = value
        if changes and self.on_change is not None:
            try:
                self.on_change(changes)
            except ValueError as err:
                return SetParametersResult(successful=False, reason=str(err))
        self.values.update(changes)
        return SetParametersResult(successful=True)


class UnknownParameterError(ValueError):
    """Start-up overrides of parameters the node does not declare; already logged by the node."""


def nearest(name: str, names) -> str | None:
    """The declared name closest to ``name`` (difflib similarity ratio at least 0.6; of equally
    close ones the first in sorted order), or None."""
    def ratio(other: str) -> float:
        return difflib.SequenceMatcher(None, name, other).ratio()

    scored = sorted((-ratio(n), n) for n in set(names))
    return scored[0][1] if scored and -scored[0][0] >= 0.6 else None


def undeclared_overrides(node: Node) -> list[str]:
    """The names given to ``node`` at start-up (command line ``-p``, params files, constructor
    overrides) that it has not declared. rclpy keeps them in ``Node._parameter_overrides``, the
    dict ``declare_parameter`` reads them from (no public accessor in rclpy 7)."""
    overrides = getattr(node, "_parameter_overrides", None) or {}
    return sorted(name for name in overrides if not node.has_parameter(name))


def unknown_parameters_message(unknown: list[str], declared) -> str:
    """``unknown parameter 'mdoe' (did you mean 'mode'?)``, all of ``unknown`` on one line."""
    parts = []
    for name in unknown:
        near = nearest(name, declared)
        parts.append(f"'{name}' (did you mean '{near}'?)" if near else
                     f"'{name}' (no declared parameter is close)")
    return f"unknown parameter{'s' if len(parts) > 1 else ''} " + ", ".join(parts)


def refuse_undeclared(node: Node) -> None:
    """Log one ERROR line naming every undeclared start-up parameter of ``node`` and the nearest
    declared name of each, and raise :class:`UnknownParameterError`; nothing when all are declared."""
    unknown = undeclared_overrides(node)
    if not unknown:
        return
    declared = node.list_parameters([], 0).names  # depth 0: every name, recursively
    message = unknown_parameters_message(unknown, declared)
    node.get_logger().error(message)
    raise UnknownParameterError(f"{node.get_fully_qualified_name()}: {message}")
