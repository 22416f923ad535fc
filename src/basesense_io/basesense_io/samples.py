"""The samples CSV of ``basesense estimate`` and ``basesense identify`` (and the identification node).

One row per sample, a header row first, comma separated:

- ``time``: s, strictly increasing;
- ``<joint>.position`` for every joint of the URDF (rad); optionally ``<joint>.velocity`` (rad/s)
  and ``<joint>.effort`` (N·m) for every joint;
- ``force.x force.y force.z torque.x torque.y torque.z``: the wrench the arm exerts on the sensor,
  sensor frame, about its centre (N, N·m);
- other columns are ignored, except a ``<name>.position`` whose joint the URDF lacks (an error: the
  file is probably from another robot) and a column named twice (an error: which one is meant?).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from basesense_io.errors import InputError
from basesense_io.table import read_table

WRENCH_COLUMNS = ("force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z")


@dataclass
class SampleColumns:
    """The columns of a samples CSV, in the URDF's joint order."""

    path: Path
    time_text: list[str]  # the time cells as written (estimate copies them to its output)
    time: np.ndarray  # (N,) s
    position: np.ndarray  # (N, n) rad
    wrench: np.ndarray  # (N, 6)
    velocity: np.ndarray | None = None  # (N, n) rad/s
    effort: np.ndarray | None = None  # (N, n) N·m
    extra: dict[str, np.ndarray] = field(default_factory=dict)


def read_samples_csv(path: str | Path, joint_names, extra_columns=()) -> SampleColumns:
    """The samples CSV ``path`` for an arm with ``joint_names``; ``extra_columns`` are read too when
    present (numbers). InputError (file, line, column, what was expected) for anything else."""
    table = read_table(path, "samples CSV")
    joint_names = list(joint_names)
    unknown = [h for h in table.header if h.endswith(".position") and h[:-len(".position")] not in joint_names]
    if unknown:
        raise InputError(table.path, f"column '{unknown[0]}'",
                         f"unknown joint '{unknown[0][:-len('.position')]}'; the URDF's joints are {joint_names}")
    required = ["time"] + [f"{j}.position" for j in joint_names] + list(WRENCH_COLUMNS)
    table.require(required, f" (one '<joint>.position' column per URDF joint: {joint_names})"
                  if any(c.endswith(".position") for c in table.missing(required)) else "")
    if not table.rows:
        raise InputError(table.path, "", "a header but no data rows")
    data = table.numbers(required)
    table.increasing("time", data[:, 0])
    n = len(joint_names)
    optional = {}
    for kind in ("velocity", "effort"):
        cols = [f"{j}.{kind}" for j in joint_names]
        optional[kind] = table.numbers(cols) if not table.missing(cols) else None
    extra = {c: table.numbers([c])[:, 0] for c in extra_columns if table.has(c)}
    return SampleColumns(table.path, table.text("time"), data[:, 0], data[:, 1:1 + n], data[:, 1 + n:],
                         optional["velocity"], optional["effort"], extra)
