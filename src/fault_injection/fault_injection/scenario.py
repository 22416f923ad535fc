"""Fault scenarios: what goes wrong, when, how much and where, read from YAML (pure, no ROS).

A scenario file::

    seed: 7                      # seeds the noise bursts (optional, default 0)
    faults:                      # applied in this order, each to the output of the one before
      - class: offset            # one of FAULT_CLASSES
        name: mz-offset          # optional label (default <class>-<index>)
        onset: 2.0               # s after the first sample the injector sees
        duration: 1.0            # s; 0 = exactly one sample; .inf = to the end of the run
        axis: torque.z           # wrench faults: one axis name or a list (see AXES)
        size: 50.0               # what the class reads it as (below)

A fault is active on the samples whose time t (their stamp minus the first sample's stamp) satisfies
``onset <= t < onset + duration``; a fault of duration 0 acts on exactly one sample, the first with
``t >= onset``. Time is the samples' stamps, never the wall clock, so a lockstep run with faults is
as repeatable as one without.

Classes and what ``size`` means (wrench in N and N·m on the named axes):

=================  ==================================================================================
``spike``          ``size`` added to the axes (default one sample: ``duration: 0``)
``offset``         ``size`` added to the axes (a step in the reading's zero)
``drift``          ``size`` · (t − onset) added (``size`` in N/s or N·m/s); gone when the fault ends
``stuck``          the axes (default all six) frozen at the reading of the sample before onset
``dropout``        samples not relayed at all
``nan``            the axes set to ``value`` (``nan``, ``inf`` or ``-inf``; default ``nan``)
``out_of_range``   the axes set to ``size`` (an implausible value, e.g. -1e7 N)
``noise``          zero-mean Gaussian noise of standard deviation ``size`` added to the axes
``stale_stamp``    the values are current but the stamp lags by ``size`` s
``duplicate_stamp`` the values are current but every stamp is that of the last sample before onset
``stray_command``  a second publisher on the command topic: ``size`` N·m on ``joint`` (index in the
                   command's joint order), the other entries 0, ``length`` entries (default: the
                   length of the commands on the topic), ``rate`` commands per second of sample time
``kill_node``      ``node`` (a node name) is killed with SIGKILL at onset, by the launcher
                   (``basesense fault``); the stream itself is unchanged (combine with a ``dropout``
                   of ``duration: .inf`` to cut the node's input at the same sample, repeatably)
=================  ==================================================================================
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any


AXES = ("force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z")
#: classes acting on the wrench values of named axes
VALUE_CLASSES = ("spike", "offset", "drift", "stuck", "nan", "out_of_range", "noise")
#: classes acting on whole samples (relay or not, stamps)
SAMPLE_CLASSES = ("dropout", "stale_stamp", "duplicate_stamp")
#: classes acting outside the wrench stream
OTHER_CLASSES = ("stray_command", "kill_node")
FAULT_CLASSES = VALUE_CLASSES + SAMPLE_CLASSES + OTHER_CLASSES

COMMON_KEYS = ("class", "name", "onset", "duration")
#: class -> (required keys, optional keys with their defaults) beside COMMON_KEYS
CLASS_KEYS: dict[str, tuple[tuple[str, ...], dict[str, Any]]] = {
    "spike": (("axis", "size"), {"duration": 0.0}),
    "offset": (("axis", "size", "duration"), {}),
    "drift": (("axis", "size", "duration"), {}),
    "stuck": (("duration",), {"axis": list(AXES)}),
    "dropout": (("duration",), {}),
    "nan": (("axis", "duration"), {"value": "nan"}),
    "out_of_range": (("axis", "size", "duration"), {}),
    "noise": (("axis", "size", "duration"), {}),
    "stale_stamp": (("size", "duration"), {}),
    "duplicate_stamp": (("duration",), {}),
    "stray_command": (("size", "duration"), {"joint": 0, "rate": 50.0, "length": None}),
    "kill_node": (("node",), {"duration": math.inf}),
}
NAN_VALUES = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}


class ScenarioError(ValueError):
    """A scenario that cannot be used; the message names the file, the key and what was expected."""


@dataclass(frozen=True)
class Fault:
    """One fault of a :class:`Scenario` (module docstring: the classes and their fields).

    ``axes`` are indices into :data:`AXES`; ``duration`` is in s (0: one sample, inf: to the end);
    ``value`` is the ``nan`` class's non-finite value; ``joint``, ``rate`` (Hz) and ``length`` the
    stray command's target index, rate and length (None: as the commands seen); ``node`` the node a
    ``kill_node`` fault kills.
    """

    kind: str
    name: str
    onset: float
    duration: float
    size: float = 0.0
    axes: tuple[int, ...] = ()
    value: float = math.nan
    joint: int = 0
    rate: float = 50.0
    length: int | None = None
    node: str = ""

    @property
    def end(self) -> float:
        """s, the end of the active window (``onset`` for a one-sample fault)."""
        return self.onset + self.duration

    def window(self, t: float) -> bool:
        """True if a sample at ``t`` (s since the first sample) lies in ``[onset, onset + duration)``."""
        return self.onset <= t < self.end

    def describe(self) -> str:
        """One line: class, target, size and window."""
        torque = [i >= 3 for i in self.axes]
        unit = "N·m" if all(torque) else ("N" if not any(torque) else "N or N·m")
        what = {"kill_node": f"node {self.node}",
                "stray_command": f"{self.size:g} N·m on command[{self.joint}] at {self.rate:g} Hz"
                                 f"{'' if self.length is None else f', {self.length} entries'}",
                "nan": f"{self.value} on {', '.join(self.axis_names)}",
                "out_of_range": f"{', '.join(self.axis_names)} set to {self.size:g} {unit}",
                "drift": f"{self.size:g} {unit}/s on {', '.join(self.axis_names)}",
                "noise": f"sigma {self.size:g} {unit} on {', '.join(self.axis_names)}",
                "stale_stamp": f"stamps {self.size:g} s late",
                "dropout": "no sample relayed", "duplicate_stamp": "stamp frozen",
                "stuck": f"{', '.join(self.axis_names)} frozen"}.get(
                    self.kind, f"{self.size:+g} {unit} on {', '.join(self.axis_names)}")
        span = "one sample" if self.duration == 0 else ("to the end" if math.isinf(self.duration)
                                                        else f"for {self.duration:g} s")
        return f"{self.name}: {self.kind}, {what}, from t = {self.onset:g} s, {span}"

    @property
    def axis_names(self) -> list[str]:
        """The wrench axes the fault acts on, by name (``force.x`` ... ``torque.z``)."""
        return [AXES[i] for i in self.axes]


@dataclass(frozen=True)
class Scenario:
    """Faults applied in order to one wrench stream (and its command topic), with the noise seed."""

    faults: tuple[Fault, ...] = ()
    seed: int = 0
    source: str = "<scenario>"

    @property
    def classes(self) -> list[str]:
        """The class of each fault, in order."""
        return [f.kind for f in self.faults]

    def describe(self) -> str:
        """The timeline, one fault a line."""
        lines = [f"{self.source}: seed {self.seed}, {len(self.faults)} fault(s)"]
        lines += [f"  {f.describe()}" for f in self.faults]
        return "\n".join(lines)


def _number(value: Any, where: str, low: float | None = None, allow_inf: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        hint = ""
        try:
            float(value)
            hint = " (YAML reads 1e7 as text: write 1.0e+7)"
        except (TypeError, ValueError):
            pass
        raise ScenarioError(f"{where}: expected a number, got {value!r}{hint}")
    x = float(value)
    if math.isnan(x) or (math.isinf(x) and not allow_inf):
        raise ScenarioError(f"{where}: expected a finite number{' or .inf' if allow_inf else ''}, got {value!r}")
    if low is not None and x < low:
        raise ScenarioError(f"{where}: must be >= {low:g}, got {value!r}")
    return x


def _axes(value: Any, where: str) -> tuple[int, ...]:
    names = [value] if isinstance(value, str) else value
    if not isinstance(names, list) or not names:
        raise ScenarioError(f"{where}: expected an axis name or a non-empty list of them ({', '.join(AXES)})")
    out = []
    for name in names:
        if name not in AXES:
            raise ScenarioError(f"{where}: {name!r} is not an axis; axes are {', '.join(AXES)}")
        if AXES.index(name) in out:
            raise ScenarioError(f"{where}: axis {name!r} is listed twice")
        out.append(AXES.index(name))
    return tuple(out)


def fault_from_dict(data: Any, where: str, index: int = 0) -> Fault:
    """One :class:`Fault` from its YAML mapping; ``where`` prefixes every error (file and key)."""
    if not isinstance(data, Mapping):
        raise ScenarioError(f"{where}: expected a mapping with class, onset, ..., got {data!r}")
    kind = data.get("class")
    if kind not in CLASS_KEYS:
        raise ScenarioError(f"{where}.class: {kind!r} is not a fault class; classes are {', '.join(FAULT_CLASSES)}")
    required, optional = CLASS_KEYS[kind]
    allowed = set(COMMON_KEYS) | set(required) | set(optional)
    unknown = sorted(set(map(str, data)) - allowed)
    if unknown:
        raise ScenarioError(f"{where}: unknown key(s) {', '.join(unknown)} for class {kind}; "
                            f"it takes {', '.join(sorted(allowed))}")
    if "onset" not in data:
        raise ScenarioError(f"{where}.onset: required (s after the first sample)")
    missing = [k for k in required if k not in data]
    if missing:
        raise ScenarioError(f"{where}: class {kind} needs {', '.join(missing)}")
    get = {**optional, **data}.get
    name = get("name", f"{kind}-{index}")
    if not isinstance(name, str) or not name:
        raise ScenarioError(f"{where}.name: expected a non-empty string, got {name!r}")
    fields: dict[str, Any] = dict(kind=kind, name=name, onset=_number(data["onset"], f"{where}.onset", 0.0),
                                  duration=_number(get("duration"), f"{where}.duration", 0.0, allow_inf=True))
    if "size" in required:
        low = 0.0 if kind in ("noise", "stale_stamp") else None
        fields["size"] = _number(data["size"], f"{where}.size", low)
        if kind == "stale_stamp" and fields["size"] == 0:
            raise ScenarioError(f"{where}.size: a stale stamp needs a lag > 0 s")
    if "axis" in required or "axis" in optional:
        fields["axes"] = _axes(get("axis"), f"{where}.axis")
    if kind == "nan":
        value = str(get("value")).lower().lstrip("+").replace(".inf", "inf").replace(".nan", "nan")
        if value not in NAN_VALUES:
            raise ScenarioError(f"{where}.value: expected nan, inf or -inf, got {get('value')!r}")
        fields["value"] = NAN_VALUES[value]
    if kind == "stray_command":
        joint, length = get("joint"), get("length")
        if isinstance(joint, bool) or not isinstance(joint, int) or joint < 0:
            raise ScenarioError(f"{where}.joint: expected an index >= 0 into the command, got {joint!r}")
        if length is not None and (isinstance(length, bool) or not isinstance(length, int) or length < 1):
            raise ScenarioError(f"{where}.length: expected a whole number >= 1 of entries, got {length!r}")
        if length is not None and joint >= length:
            raise ScenarioError(f"{where}.joint: index {joint} does not fit a command of {length} entries")
        fields.update(joint=joint, length=length, rate=_number(get("rate"), f"{where}.rate", 0.0))
        if fields["rate"] == 0:
            raise ScenarioError(f"{where}.rate: must be > 0 commands per second")
    if kind == "kill_node":
        node = get("node")
        if not isinstance(node, str) or not node.strip("/"):
            raise ScenarioError(f"{where}.node: expected the name of a node of the graph, got {node!r}")
        fields["node"] = node
    return Fault(**fields)


def scenario_from_dict(data: Any, source: str = "<scenario>") -> Scenario:
    """A :class:`Scenario` from a parsed YAML document; errors name ``source`` and the key."""
    if not isinstance(data, Mapping):
        raise ScenarioError(f"{source}: expected a mapping with a 'faults:' list, got {type(data).__name__}")
    unknown = sorted(set(map(str, data)) - {"seed", "faults", "description"})
    if unknown:
        raise ScenarioError(f"{source}: unknown top-level key(s) {', '.join(unknown)}; allowed: description, "
                            "faults, seed")
    seed = data.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ScenarioError(f"{source}: seed: expected a whole number >= 0, got {seed!r}")
    faults = data.get("faults")
    if not isinstance(faults, list):
        raise ScenarioError(f"{source}: faults: expected a list of faults, got {faults!r}")
    parsed = tuple(fault_from_dict(f, f"{source}: faults[{i}]", i) for i, f in enumerate(faults))
    names = [f.name for f in parsed]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ScenarioError(f"{source}: faults: the name(s) {', '.join(twice)} are used twice; names must differ")
    return Scenario(parsed, seed, source)


def load_scenario(path: Path | str) -> Scenario:
    """Read a scenario YAML file (:func:`scenario_from_dict`); every error names the file."""
    from basesense_io import InputError
    from basesense_io.yamldoc import load_yaml

    path = Path(path)
    if not path.exists():
        raise ScenarioError(f"scenario file {str(path)!r} not found")
    try:
        data = load_yaml(path, "scenario file")  # text and syntax checked, with line and column
    except InputError as err:
        raise ScenarioError(str(err)) from None
    return scenario_from_dict(data if data is not None else {}, str(path))
