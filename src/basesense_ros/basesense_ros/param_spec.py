"""Parameter specs of the basesense nodes, pure Python (no ROS): name, default, description, range,
unit, and the validation that gives the reason a value is refused.

The rclpy side (:mod:`basesense_ros.params`) declares them on a node with descriptors; offline tools
(tuning, twins, simulated data) read a params YAML against the same specs without ROS.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Callable

Check = Callable[[Any], "str | None"]


@dataclass(frozen=True)
class Param:
    """One parameter: name, default (its type fixes the parameter type), description and limits.

    ``low``/``high`` bound a number or every element of a number array; ``choices`` lists the allowed
    strings; ``length`` fixes an array's length (None = any); ``check`` returns a reason or None.
    """

    name: str
    default: Any
    description: str
    low: float | None = None
    high: float | None = None
    choices: tuple[str, ...] | None = None
    length: int | None = None
    read_only: bool = False
    check: Check | None = None
    unit: str = ""

    def validate(self, value: Any) -> str | None:
        """The reason ``value`` is not acceptable, or None."""
        values = list(value) if isinstance(value, (list, tuple)) else [value]
        if isinstance(self.default, list) and self.length is not None and len(values) != self.length:
            return f"{self.name} needs {self.length} values, got {len(values)}: {list(values)}"
        for v in values:
            if isinstance(v, float) and not math.isfinite(v):
                return f"{self.name} must be finite, got {v}"
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                if self.low is not None and v < self.low:
                    return f"{self.name} = {v} is below its minimum {self.low}{' ' + self.unit if self.unit else ''}"
                if self.high is not None and v > self.high:
                    return f"{self.name} = {v} is above its maximum {self.high}{' ' + self.unit if self.unit else ''}"
            if self.choices is not None and v not in self.choices:
                return f"{self.name} = '{v}' is not one of {list(self.choices)}"
        return self.check(value) if self.check else None


def flatten(tree: Mapping, prefix: str = "") -> dict:
    """Nested ros__parameters YAML as the flat dotted names ROS gives the parameters."""
    flat = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat.update(flatten(value, name + "."))
        else:
            flat[name] = value
    return flat
